# Resolution convergence study (issue 6): 0 and 24 deg x gate instant|lift at five spacings,
# l0 = 1/50, 1/70, 1/100, 1/140, 1/200 m (0.02, 0.0143, 0.01, 0.00714, 0.005): refinement ratios 1.4 and
# 1.43 (about sqrt 2). With the reconstruction of study.md (L = 0.51 m, H = 0.258 m at 0 deg) no
# spacing of the range divides both L and H, so the lattice rounds them (the run prints each
# adjustment) and the fluid area differs from q = 0.1317 m^2 by up to a few % at the coarsest
# spacings; such a volume error, not the method's, made the front converge non-monotonically in a
# trial run with the earlier geometry. Richardson extrapolation from the three finest handles the
# slightly unequal ratios.
#
# COST. With the viscous time-step limit (dt ~ l0^2 / nu, which sets dt for the syrup at every spacing
# here) and N ~ 1/l0^2 particles, a case costs ~ t_end / l0^4 particle-steps: halving l0 costs 16x.
# Run to 20 s everywhere, the l0 = 0.005 m cases alone would take ~2 h each. So t_end falls with l0:
#
#   l0 (m)    t_end (s)   why
#   0.02      20          cheap (~30 s a case): the late-time t^(1/5), t^(1/3) laws, the thesis's 20 s
#   0.0143    20          cheap (~2 min): the late-time laws at a second spacing
#   0.01      10          the thesis's spacing; the late-time law over 5-10 s
#   0.00714   5           reaches the fixed comparison times 0.5, 1, 2, 3 s (and 5 s)
#   0.005     3           reaches the comparison times 0.5, 1, 2, 3 s
#   0.0025    3           the finest, semi-implicit pressure only (below)
#
# Each spacing runs with three schemes: WC-MPS with explicit and with implicit viscosity (issue 9):
# implicit lifts the viscous limit, so its dt is the acoustic one (2.8x to 5.6x larger at 0.01 and
# 0.005 m) at the price of a few conjugate-gradient iterations per step; and the semi-implicit
# pressure (issue 15), whose dt follows the flow (no sound speed) at the price of a pressure
# Poisson solve per step. The report's speed-against-error plot shows all three. The issue's
# l0 = 0.0025 m runs with the semi-implicit pressure alone (issue 15; 4 cases, 3 s each): its step
# follows the flow, while the weakly-compressible schemes' would cost 16x (explicit viscosity: 256x
# in particle-steps) the 0.005 m cases. campaigns/convergence-semi-implicit.yaml runs that scheme's
# 24 cases alone (measured in its header).
#
# The observed order and the GCI are taken at the fixed times 0.5, 1, 2 and 3 s, which every spacing
# reaches; the error against the late-time law uses each run's last half. 64 cases (40 before the
# semi-implicit pressure, 60 before its l0 = 0.0025 m). The dry run's
# estimate (39 min) uses the throughput measured in this campaign; on this 2-core machine the study
# took 33 min (1967 s, before the last speed work); the longest cases (explicit, 0.005 m)
# about 5 min each.
#
# Run with `make convergence` (into runs/convergence, then the report), or
# `wcmps campaign campaigns/convergence.yaml --out runs/convergence`; resumable after an interruption.
# Reconstructed geometry as in thesis.yaml (L = 0.51 m, q = 0.1317 m^2, H = h0 + (L/2) tan(alpha)).
name: convergence
description: "Convergence in l0: slopes 0 and 24 deg x gate instant|lift, l0 = 1/50 to 1/200 m (r ~ sqrt 2; 1/400 m semi-implicit), t_end 20 to 3 s"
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
  numerics.spacing: [0.02, 0.014285714286, 0.01, 0.007142857143, 0.005, 0.0025]   # l0 = 1/50 ... 1/400 m
  numerics.viscosity: [explicit, implicit]   # issue 9: both schemes in the speed-against-error plot
  numerics.pressure: [weakly_compressible, semi_implicit]   # issue 15: the semi-implicit pressure (implicit viscosity only)
exclude:
  - { numerics.viscosity: explicit, numerics.pressure: semi_implicit }   # refused: its limit would set dt again
  - { numerics.spacing: 0.0025, numerics.pressure: weakly_compressible }   # the semi-implicit pressure only (above)
with:
  scene.slope_deg:                     # H at the gate, m (reconstructed)
    0: { scene.fill_depth: 0.258 }
    24: { scene.fill_depth: 0.372 }
  numerics.spacing:                    # t_end per spacing (see the table above); profiles within it
    0.02: { run.t_end: 20.0, output.profile_times: [0.5, 1.0, 2.0, 3.0, 5.0, 10.0, 20.0] }
    0.014285714286: { run.t_end: 20.0, output.profile_times: [0.5, 1.0, 2.0, 3.0, 5.0, 10.0, 20.0] }
    0.01: { run.t_end: 10.0, output.profile_times: [0.5, 1.0, 2.0, 3.0, 5.0, 10.0] }
    0.007142857143: { run.t_end: 5.0, output.profile_times: [0.5, 1.0, 2.0, 3.0, 5.0] }
    0.005: { run.t_end: 3.0, output.profile_times: [0.5, 1.0, 2.0, 3.0] }
    0.0025: { run.t_end: 3.0, output.profile_times: [0.5, 1.0, 2.0, 3.0] }
