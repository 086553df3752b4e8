# Water dam-break: Koshizuka & Oka (1996) geometry, compared with Martin & Moyce (1952), n^2 = 2.
# A water column a = 0.146 m wide and 2a high against the left wall of a tank 4a wide; gate removed
# at t = 0. Lengths in metres, times in seconds.
name: water-dam-break
fluid:
  density: 1000.0        # kg/m^3
  viscosity: 1.0e-3      # Pa s
scene:
  kind: water_column
  column_width: 0.146    # a, m
  column_height: 0.292   # 2a, m
  tank_width: 0.584      # 4a, m
  wall_height: 0.6       # m
numerics:
  spacing: 0.0073        # l0, m (Koshizuka & Oka; the thesis's 1340 particles)
  collision: true        # Koshizuka's particle collision: keeps the impact jet out of the wall
run:
  t_end: 0.4             # s; water reaches the right wall at about 0.29 s
output:
  interval: 0.005        # s
  profile_times: [0.1, 0.2]
