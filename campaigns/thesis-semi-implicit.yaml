# The thesis study (campaigns/thesis.yaml) with the semi-implicit pressure of the original MPS
# (issue 15): a pressure Poisson equation instead of the Tait equation, implicit viscosity, and a
# time step set by the flow and gravity, not by a sound speed.
#
# RECONSTRUCTED GEOMETRY (shared/reference/study.md): the thesis's Tables 4-1, 4-2 and A.1 are lost.
# Reservoir length L = 0.51 m along the bed (0.51 m x 0.30 m reservoir) and the same fluid area
# q = 56.1 kg / (1420 kg/m^3 x 0.30 m) = 0.1317 m^2 for every slope (the horizontal run: 56.1 kg filled
# to 0.258 m), so the depth at the gate is H = h0 + (L/2) tan(alpha) = 0.258, 0.285, 0.312, 0.341,
# 0.372 m. The canal: the flume's 4 m plane (canal_length in the base case).
# Who has the published tables puts L under `set:` (scene.reservoir_length) and H under `with:`;
# nothing else changes.
#
# Run with `wcmps campaign campaigns/thesis-semi-implicit.yaml --out runs/thesis-semi-implicit`;
# list the cases and their cost with `wcmps campaign campaigns/thesis-semi-implicit.yaml --dry-run`.
name: thesis-semi-implicit
description: "Semi-implicit pressure (PPE) with implicit viscosity: glucose-syrup dam-break, slopes 0-24 deg x gate instant|lift, l0 = 0.01 m, 20 s (reconstructed geometry)"
base: ../cases/thesis-dam-break.yaml
set:
  run.t_end: 20.0                      # s
  numerics.pressure: semi_implicit     # PPE by CG; implicit viscosity follows; dt = min(flow, C sqrt(l0/g))
  numerics.ppe.memory: 0.75            # the prediction applies 0.75 of the last pressure's gradient,
  numerics.ppe.gravity_coef: 0.2       # so gravity compresses it 4x less and C can double: measured
                                       # (back to back, 2026-12-20) ten cases in 88.2 and 78.0 s against
                                       # 133.7 s with the plain scheme (memory 0, C 0.1), 772 s with
                                       # WC-MPS and implicit viscosity, 1314 s explicit (thesis.yaml);
                                       # before, 101.7 s against 151.0 s; half the steps, fronts at
                                       # 20 s within -0.12 .. +0.34 % of its; the still syrup tank's
                                       # interior within 1.30 % of hydrostatic (plain 1.09 %); fronts at
                                       # l0 = 0.02 m within 1.12 % of WC-MPS (tests/validation_semi_implicit.rs).
  # Measured, not kept: gravity_coef 0.2 with relaxation 0.8 and no memory: ten cases in 111.6 s
  # against 145.9 s, but 2.7x the still tank's pressure noise and the 18 deg front 2.1 % from
  # explicit WC-MPS; memory 1 (the incremental pressure): the tank's interior 7 % off; memory 0.9
  # with gravity_coef 0.3 and 0.85 with 0.25 (about the same (1 - memory) C^2): 10 and 3 of the ten
  # cases stopped in the first 2 s, a particle through the bed under the gate. The memory with
  # gravity_coef 0.2 is for l0 = 0.01-0.02 m: at 0.005 and 0.0025 m (convergence-semi-implicit's
  # finest spacings) all eight cases stopped at 0.36-2.2 s, a particle through the bed; that
  # campaign keeps the plain scheme.
  scene.reservoir_length: 0.51         # L, m (reconstructed)
  scene.reconstructed_geometry: true
  scene.note: "L = 0.51 m, W = 0.30 m, q = 0.1317 m^2 (56.1 kg filled to 0.258 m on the horizontal bed), H = h0 + (L/2) tan(alpha): reconstructed (study.md, from Ancey, Cochard & Andreini 2009 as re-used by NEREUS_CFD and REEF3D); the thesis's tables are lost"
  output.interval: 0.1                 # s between rows of series.csv
  output.profile_times: [0.5, 1.0, 5.0, 10.0, 20.0]   # s; the thesis shows 0.5 s and 20 s
  output.snapshot_every: 0.5           # s: VTK snapshots (snapshots/*.vtu, snapshots.pvd)
  output.checkpoint_every: 1.0         # s simulated (a few s of wall time at l0 = 0.01 m): a
                                       # killed campaign loses at most that much of each case
matrix:
  scene.slope_deg: [0, 6, 12, 18, 24]  # bed inclination, degrees
  scene.gate.method: [instant, lift]   # method 1 | method 2 (lifted at 0.375 m/s)
  numerics.spacing: [0.01]             # l0, m (the thesis's)
with:
  scene.slope_deg:                     # H at the gate, m (reconstructed)
    0: { scene.fill_depth: 0.258 }
    6: { scene.fill_depth: 0.285 }
    12: { scene.fill_depth: 0.312 }
    18: { scene.fill_depth: 0.341 }
    24: { scene.fill_depth: 0.372 }
