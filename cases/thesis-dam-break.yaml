# The thesis's dam-break of glucose syrup: 0 deg bed, gate removed at once (method 1), l0 = 0.01 m.
#
# RECONSTRUCTED GEOMETRY: the thesis's Tables 4-1, 4-2 and A.1 (reservoir length, canal width,
# H and h0 per slope) are lost. This case uses the reconstruction of shared/reference/study.md:
# L = 0.5 m, the same fluid area q = 0.1 m^2 for every slope, H = h0 + (L/2) tan(alpha).
# Put the published values in scene.reservoir_length and scene.fill_depth when you have them.
name: thesis-dam-break
fluid:
  density: 1420.0        # kg/m^3, glucose syrup 95.8 % at 20 C
  viscosity: 350.0       # Pa s
scene:
  kind: dam_break
  slope_deg: 0.0         # bed inclination, degrees
  canal_length: 3.0      # m
  wall_height: 0.5       # m
  reservoir_length: 0.5  # L, m (reconstructed)
  fill_depth: 0.2        # H at the gate, m (reconstructed: h0 + (L/2) tan(alpha))
  gate:
    method: instant      # instant | lift
    speed: 0.375         # m/s (lift only: 0.30 m in 0.8 s)
  reconstructed_geometry: true
  note: "L, H and q reconstructed (study.md); the thesis's tables are lost"
numerics:
  spacing: 0.01          # l0, m
run:
  t_end: 20.0            # s
output:
  interval: 0.1          # s
  profile_times: [0.5, 1.0, 5.0, 20.0]
