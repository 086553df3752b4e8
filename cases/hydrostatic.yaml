# Hydrostatic tank: fluid at rest; the bed pressure must settle at rho g H.
name: hydrostatic
fluid:
  density: 1000.0        # kg/m^3 (water)
  viscosity: 1.0e-3      # Pa s
scene:
  kind: hydrostatic_tank
  tank_width: 0.2        # m
  fill_depth: 0.2        # H, m
  wall_height: 0.3       # m
numerics:
  spacing: 0.01          # m
run:
  t_end: 1.0             # s
output:
  interval: 0.01
