# The thesis's dam-break of glucose syrup: 0 deg bed, gate removed at once (method 1), l0 = 0.01 m.
#
# RECONSTRUCTED GEOMETRY (the thesis's Tables 4-1, 4-2, A.1 are lost): shared/reference/study.md, from
# Ancey, Cochard & Andreini (2009): a 0.51 m x 0.30 m reservoir, 56.1 kg filled to 0.258 m on the flat
# bed, so q = 0.1317 m^2 for every slope and H = h0 + (L/2) tan(alpha); the flume's plane is 4 m x 0.30 m.
# Put the published values in scene.reservoir_length and scene.fill_depth when you have them.
name: thesis-dam-break
fluid:
  density: 1420.0        # kg/m^3, glucose syrup 95.8 % at 20 C
  viscosity: 350.0       # Pa s
scene:
  kind: dam_break
  slope_deg: 0.0         # bed inclination, degrees
  canal_length: 4.0      # m, the flume's plane (holds every case's front to 20 s)
  wall_height: 0.5       # m
  reservoir_length: 0.51 # L, m (reconstructed)
  fill_depth: 0.258      # H at the gate, m (reconstructed: h0 + (L/2) tan(alpha))
  gate:
    method: instant      # instant | lift
    speed: 0.375         # m/s (lift only: 0.30 m in 0.8 s)
  reconstructed_geometry: true
  note: "L = 0.51 m, q = 0.1317 m^2, H and W = 0.30 m reconstructed (study.md); the thesis's tables are lost"
numerics:
  spacing: 0.01          # l0, m
run:
  t_end: 20.0            # s
output:
  interval: 0.1          # s
  profile_times: [0.5, 1.0, 5.0, 20.0]
