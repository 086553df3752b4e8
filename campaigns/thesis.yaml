# The thesis's study: five bed slopes x two gate treatments, glucose syrup, l0 = 0.01 m, to t = 20 s.
#
# RECONSTRUCTED GEOMETRY (shared/reference/study.md): the thesis's Tables 4-1, 4-2 and A.1 are lost.
# Reservoir length L = 0.51 m along the bed (0.51 m x 0.30 m reservoir) and the same fluid area
# q = 56.1 kg / (1420 kg/m^3 x 0.30 m) = 0.1317 m^2 for every slope (the horizontal run: 56.1 kg filled
# to 0.258 m), so the depth at the gate is H = h0 + (L/2) tan(alpha) = 0.258, 0.285, 0.312, 0.341,
# 0.372 m. The canal: the flume's 4 m plane (canal_length in the base case).
# Who has the published tables puts L under `set:` (scene.reservoir_length) and H under `with:`;
# nothing else changes.
#
# Run with `make campaign` (or `wcmps campaign campaigns/thesis.yaml --out runs/thesis`);
# list the cases and their cost with `wcmps campaign campaigns/thesis.yaml --dry-run`.
name: thesis
description: "Glucose-syrup dam-break, slopes 0-24 deg x gate instant|lift, l0 = 0.01 m, 20 s (reconstructed geometry)"
base: ../cases/thesis-dam-break.yaml
set:
  run.t_end: 20.0                      # s
  scene.reservoir_length: 0.51         # L, m (reconstructed)
  scene.reconstructed_geometry: true
  numerics.boundary: thesis            # the thesis's walls and free surface (the default; the
                                       # experimental `extrapolated` is docs/method.md's)
  scene.note: "L = 0.51 m, W = 0.30 m, q = 0.1317 m^2 (56.1 kg filled to 0.258 m on the horizontal bed), H = h0 + (L/2) tan(alpha): reconstructed (study.md, from Ancey, Cochard & Andreini 2009 as re-used by NEREUS_CFD and REEF3D); the thesis's tables are lost"
  output.interval: 0.1                 # s between rows of series.csv
  output.profile_times: [0.5, 1.0, 5.0, 10.0, 20.0]   # s; the thesis shows 0.5 s and 20 s
  output.snapshot_every: 0.5           # s: VTK snapshots (snapshots/*.vtu, snapshots.pvd)
  output.checkpoint_every: 1.0         # s simulated (about 25 s of wall time at l0 = 0.01 m): a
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
