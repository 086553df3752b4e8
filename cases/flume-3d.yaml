# The thesis's dam-break in the flume as it was built: 3D, the syrup between no-slip side walls
# 0.30 m apart (scene.canal_width), half of it simulated with a free-slip symmetry plane at the
# centreline (scene.symmetry). Everything else as cases/thesis-dam-break.yaml; campaigns/
# flume-3d.yaml runs it beside the 2D cases with and without the side-wall drag.
name: flume-3d
fluid:
  density: 1420.0        # kg/m^3
  viscosity: 350.0       # Pa s
scene:
  kind: dam_break
  dimensions: 3
  canal_width: 0.30      # m, between the side walls
  symmetry: true         # simulate z in [0, 0.15] m
  slope_deg: 0.0
  canal_length: 4.0      # m, the flume's plane
  wall_height: 0.5       # m
  reservoir_length: 0.51 # m
  fill_depth: 0.258      # H at the gate, m (reconstructed, as in 2D)
  reconstructed_geometry: true
numerics:
  spacing: 0.02          # l0, m
  pressure: semi_implicit
run:
  t_end: 20.0            # s
output:
  interval: 0.1          # s
  profile_times: [1.0, 5.0, 20.0]
