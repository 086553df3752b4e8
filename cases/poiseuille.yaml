# Plane Poiseuille flow between no-slip plates, periodic along x, driven by a body force from rest.
# Steady centre-line speed F L^2 / (8 nu) = 0.0125 m/s here; exact transient series in physics.md section 5.
name: poiseuille
fluid:
  density: 1000.0        # kg/m^3
  viscosity: 1.0e-1      # Pa s  (nu = 1e-4 m^2/s)
scene:
  kind: channel
  flow: poiseuille
  channel_height: 0.02   # L, m
  body_force: 0.025      # F, m/s^2
numerics:
  spacing: 0.001         # m, 20 layers across the channel
run:
  t_end: 4.0             # s; diffusion time L^2/nu = 4 s
output:
  interval: 0.1
