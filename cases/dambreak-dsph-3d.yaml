# DualSPHysics's 3D dam-break (examples/main/01_DamBreak/CaseDambreak): a 0.4 x 0.3 m water
# column, 0.67 m across, in a 1.6 m tank with walls 0.4 m high, dp = 0.0085 m (about 130 000
# fluid particles), for the speed comparison of docs/speed.md. Its obstacle is left out.
name: dambreak-dsph-3d
fluid:
  density: 1000.0        # kg/m^3
  viscosity: 1.0e-3      # Pa s
scene:
  kind: water_column
  dimensions: 3
  column_width: 0.4      # m along x
  column_height: 0.3     # m
  tank_width: 1.6        # m
  wall_height: 0.4       # m
  canal_width: 0.67      # m across
numerics:
  spacing: 0.0085        # l0, m (DualSPHysics's dp)
  collision: true
run:
  t_end: 0.02            # s (the peer script's TimeMax for the speed figure)
output:
  interval: 0.01         # s
