# The hydrostatic tank in 3D: the water tank of cases/hydrostatic.yaml (0.2 m wide, 0.2 m deep)
# between side walls 0.1 m apart; the bed pressure should settle at rho g H, as in 2D.
name: hydrostatic-3d
fluid:
  density: 1000.0        # kg/m^3 (water)
  viscosity: 1.0e-3      # Pa s
scene:
  kind: hydrostatic_tank
  dimensions: 3
  tank_width: 0.2        # m, along x
  canal_width: 0.1       # m, across z (the default: tank_width)
  fill_depth: 0.2        # H, m
  wall_height: 0.3       # m
numerics:
  spacing: 0.01          # m
  # The thesis's free surface is not still (docs/hard-cases.md): in 3D its surface particles
  # slosh faster than in 2D and, without the collision model, one went through a side wall at
  # 0.36-0.94 s (measured with cfl 0.1-0.2, either wall condition, either gradient form).
  collision: true
run:
  t_end: 0.5             # s
output:
  interval: 0.01
