# The resolution study of campaigns/convergence.yaml (read its header: geometry, t_end per spacing,
# the three schemes) without its two finest spacings, l0 = 0.005 m (whose 12 cases took half the
# full study's time before the semi-implicit pressure) and 0.0025 m (semi-implicit only): four
# spacings, refinement ratios 1.4 and 1.43, Richardson extrapolation from the three finest. 48 cases; the dry run estimates about 30 min on a 2-core machine.
#
# Run with `make convergence CONVERGENCE=convergence-quick` (into runs/convergence-quick, then the
# report in report/convergence-quick), or
# `wcmps campaign campaigns/convergence-quick.yaml --out runs/convergence-quick`.
name: convergence-quick
description: "Convergence in l0 without the finest spacing: slopes 0 and 24 deg x gate instant|lift x three schemes, l0 = 1/50 to 1/140 m, t_end 20 to 5 s"
base: ../cases/thesis-dam-break.yaml
set:
  scene.reservoir_length: 0.51         # L, m (reconstructed)
  scene.reconstructed_geometry: true
  scene.note: "L = 0.51 m, W = 0.30 m, q = 0.1317 m^2 (56.1 kg filled to 0.258 m on the horizontal bed), H = h0 + (L/2) tan(alpha): reconstructed (study.md, from Ancey, Cochard & Andreini 2009 as re-used by NEREUS_CFD and REEF3D); the thesis's tables are lost"
  output.interval: 0.05                # s between rows of series.csv (the fronts at fixed times)
  output.checkpoint_every_wall_min: 10 # a killed study loses at most 10 min of each case
matrix:
  scene.slope_deg: [0, 24]
  scene.gate.method: [instant, lift]
  numerics.spacing: [0.02, 0.014285714286, 0.01, 0.007142857143]   # l0 = 1/50, 1/70, 1/100, 1/140 m
  numerics.viscosity: [explicit, implicit]   # issue 9: both schemes in the speed-against-error plot
  numerics.pressure: [weakly_compressible, semi_implicit]   # issue 15: the semi-implicit pressure (implicit viscosity only)
exclude:
  - { numerics.viscosity: explicit, numerics.pressure: semi_implicit }   # refused: its limit would set dt again
with:
  scene.slope_deg:                     # H at the gate, m (reconstructed)
    0: { scene.fill_depth: 0.258 }
    24: { scene.fill_depth: 0.372 }
  numerics.spacing:                    # t_end per spacing (see the table above); profiles within it
    0.02: { run.t_end: 20.0, output.profile_times: [0.5, 1.0, 2.0, 3.0, 5.0, 10.0, 20.0] }
    0.014285714286: { run.t_end: 20.0, output.profile_times: [0.5, 1.0, 2.0, 3.0, 5.0, 10.0, 20.0] }
    0.01: { run.t_end: 10.0, output.profile_times: [0.5, 1.0, 2.0, 3.0, 5.0, 10.0] }
    0.007142857143: { run.t_end: 5.0, output.profile_times: [0.5, 1.0, 2.0, 3.0, 5.0] }
