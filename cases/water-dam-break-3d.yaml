# The water dam-break in 3D: the Koshizuka & Oka column of cases/water-dam-break.yaml across the
# whole width between two free-slip side walls, so that it is the 2D experiment (Martin & Moyce,
# n^2 = 2). The width is 8 spacings to keep it cheap; any width gives the same 2D flow.
name: water-dam-break-3d
fluid:
  density: 1000.0        # kg/m^3
  viscosity: 1.0e-3      # Pa s
scene:
  kind: water_column
  dimensions: 3
  column_width: 0.146    # a, m
  column_height: 0.292   # 2a, m
  tank_width: 0.584      # 4a, m
  wall_height: 0.6       # m
  canal_width: 0.0584    # m across z (8 l0)
numerics:
  spacing: 0.0073        # l0, m
  collision: true        # as in 2D: keeps the impact jet out of the wall
  wall: free_slip        # the side walls hold no shear: the 2D experiment
run:
  t_end: 0.4             # s
output:
  interval: 0.005        # s
  profile_times: [0.1, 0.2]
