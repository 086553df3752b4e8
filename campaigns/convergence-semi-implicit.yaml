# The resolution study of campaigns/convergence.yaml (read its header: geometry, t_end per spacing)
# with the semi-implicit pressure alone (issue 15), down to l0 = 0.0025 m, a spacing the
# weakly-compressible schemes cannot afford here: its time step follows the flow, not a sound speed
# or the viscous limit. Six spacings, l0 = 1/50 ... 1/400 m (refinement ratios 1.4, 1.43 and 2 at
# the finest step); Richardson extrapolation from the three finest (0.00714, 0.005, 0.0025 m) at
# the fixed times 0.5, 1, 2 and 3 s. 24 cases.
#
# Measured on this project's 2-core machine (AMD EPYC, two cases side by side, one thread each):
# the 24 cases in 662 s (11.0 min; 868 s before the PPE's coarse level, the semi-implicit skin of
# 0.7 l0 and numerics.min_distance). At l0 = 0.0025 m (21 000 fluid particles) a case takes
# 155-362 s to 3 s: 1965-3952 steps, 32-42 viscous and 18 PPE iterations per step (the PPE's
# coarse level keeps them at 11-18 from 0.02 to 0.0025 m; with Jacobi alone they were 119-172).
# The lifting-gate cases take twice the steps of the instant ones: from about 1 s the fastest
# particles are isolated ones (1-6 neighbours, n = 0.03-0.4 n0) at x = 0.42-0.48 m, y = 0.20-0.25 m,
# falling at 0.5-0.9 m/s: syrup that the no-slip gate dragged up along its face stays behind above
# the draining reservoir and drips down once the gate is gone, and the flow limit C l0/|u| follows
# those drops (traced at l0 = 0.0025 m, 0 deg, 1.0-1.4 s). Before numerics.min_distance the 24 deg instant case
# at 0.0025 m stopped at t = 2.72 s (a particle through the bed, driven by a pair 0.2 l0 apart);
# it now finishes. The front at 3 s moved from l0 = 0.005 to 0.0025 m by +0.4 % (0 deg instant),
# +0.4 % (0 deg lift), -0.06 % (24 deg instant) and -0.3 % (24 deg lift).
#
# Run with `make convergence CONVERGENCE=convergence-semi-implicit` (into
# runs/convergence-semi-implicit, then the report in report/convergence-semi-implicit), or
# `wcmps campaign campaigns/convergence-semi-implicit.yaml --out runs/convergence-semi-implicit`.
# The same cases are in campaigns/convergence.yaml beside the two weakly-compressible schemes.
name: convergence-semi-implicit
description: "Convergence in l0 with the semi-implicit pressure: slopes 0 and 24 deg x gate instant|lift, l0 = 1/50 to 1/400 m, t_end 20 to 3 s"
base: ../cases/thesis-dam-break.yaml
set:
  scene.reservoir_length: 0.51         # L, m (reconstructed)
  scene.reconstructed_geometry: true
  scene.note: "L = 0.51 m, W = 0.30 m, q = 0.1317 m^2 (56.1 kg filled to 0.258 m on the horizontal bed), H = h0 + (L/2) tan(alpha): reconstructed (study.md, from Ancey, Cochard & Andreini 2009 as re-used by NEREUS_CFD and REEF3D); the thesis's tables are lost"
  output.interval: 0.05                # s between rows of series.csv (the fronts at fixed times)
  output.checkpoint_every_wall_min: 10 # a killed study loses at most 10 min of each case
  numerics.pressure: semi_implicit     # its viscosity is implicit (the default that follows)
matrix:
  scene.slope_deg: [0, 24]
  scene.gate.method: [instant, lift]
  numerics.spacing: [0.02, 0.014285714286, 0.01, 0.007142857143, 0.005, 0.0025]   # l0 = 1/50 ... 1/400 m
with:
  scene.slope_deg:                     # H at the gate, m (reconstructed)
    0: { scene.fill_depth: 0.258 }
    24: { scene.fill_depth: 0.372 }
  numerics.spacing:                    # t_end per spacing, as in convergence.yaml; profiles within it
    0.02: { run.t_end: 20.0, output.profile_times: [0.5, 1.0, 2.0, 3.0, 5.0, 10.0, 20.0] }
    0.014285714286: { run.t_end: 20.0, output.profile_times: [0.5, 1.0, 2.0, 3.0, 5.0, 10.0, 20.0] }
    0.01: { run.t_end: 10.0, output.profile_times: [0.5, 1.0, 2.0, 3.0, 5.0, 10.0] }
    0.007142857143: { run.t_end: 5.0, output.profile_times: [0.5, 1.0, 2.0, 3.0, 5.0] }
    0.005: { run.t_end: 3.0, output.profile_times: [0.5, 1.0, 2.0, 3.0] }
    0.0025: { run.t_end: 3.0, output.profile_times: [0.5, 1.0, 2.0, 3.0] }
