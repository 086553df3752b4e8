# Hard cases (issue 7): the solver pushed where it may blow up, each checked afterwards by
# `wcmps campaign runs/hard --check` (no NaN, no fluid outside the walls or lost, fluid volume plus
# outflow within 2 % of the initial one, outflow within the case's allowance, kinetic energy at
# most the potential energy the fluid can release: E_p(0) - E_p of its lowest state). A `cases:`
# list: each case is the base with the campaign's `set:` and then its own `set:` applied (or its
# own `base:`). Each case may say what the checker expects of it:
#   expect: finish (default) | guard_stop   # a guard's stop of a case expected to finish FAILS
#   max_outflow: 0.0                        # fraction of the initial fluid volume that may leave
#                                           # over a wall's top (0 to 1; default 0)
#   max_drift: 0.1                          # l0: no fluid particle further from its start (a
#                                           # fluid that must stay at rest; default: no bound)
# Every case here is expected to finish with no outflow.
#
# Run in full with `make hard` (into runs/hard, then the table of checks); tests/hard.rs runs it
# at reduced size. Syrup geometry as in thesis.yaml (reconstructed: L = 0.51 m, q = 0.1317 m^2).
name: hard
description: "Hard cases: water impact to T = 8, 24 deg with the lifting gate, mu x 10, l0 = 0.02 m, a three-layer fill, 100 s on 6 deg, a gate lifted ten times faster, still water and syrup tanks that must not move"
base: ../cases/thesis-dam-break.yaml
set:
  output.interval: 0.1                 # s
  output.profile_times: [0.5]          # s
  output.checkpoint_every: 5.0         # s simulated: the checker reads the last checkpoint
cases:
  # Water column a = 0.146 m (Koshizuka & Oka) past the impact on the right wall (about 0.29 s)
  # and the jet up the wall and back: T = t sqrt(2 g / a) = 8 at t = 0.69 s. Walls raised from
  # 0.6 m to 1.0 m: measured at l0 = 0.0073 m (issue 17), the jet runs up the right wall to
  # 0.645 m (t = 0.645 s), folds over, and its spray flies across to the left wall, which it
  # meets at 0.710 m (t = 0.640 s; with the 0.6 m wall one particle left over its top there); the
  # highest fluid of the run is at 0.770 m (t = 0.665 s, mid-tank). 1.0 m keeps 0.23 m above it.
  water-impact-T8:
    base: ../cases/water-dam-break.yaml
    expect: finish
    max_outflow: 0.0
    set:
      scene.wall_height: 1.0           # m (0.6 m in water-dam-break.yaml)
      run.t_end: 0.69                  # s (T = 8)
      output.interval: 0.005           # s
      output.profile_times: [0.1, 0.2]
      output.checkpoint_every: 0.1     # s
  # The steepest bed of the study with the gate lifted as in the experiments.
  syrup-24deg-lift:
    set:
      scene.slope_deg: 24
      scene.fill_depth: 0.372          # m (reconstructed H at 24 deg)
      scene.gate.method: lift
      run.t_end: 20.0                  # s
  # Ten times the syrup's viscosity: the explicit viscous limit l0^2/nu sets a tiny step.
  mu-3500:
    set:
      fluid.viscosity: 3500.0          # Pa s
      numerics.spacing: 0.02           # m
      run.t_end: 20.0                  # s
  # The coarsest spacing of the study's convergence range.
  coarse-dx-0.02:
    set:
      numerics.spacing: 0.02           # m
      run.t_end: 20.0                  # s
  # A thin fill: three particle layers at the coarsest spacing (H = 3 l0).
  thin-3-layers:
    set:
      numerics.spacing: 0.02           # m
      scene.fill_depth: 0.06           # m = 3 l0
      run.t_end: 20.0                  # s
  # A long run: the current creeping down 6 deg for 100 s.
  long-100s-6deg:
    set:
      scene.slope_deg: 6
      scene.fill_depth: 0.285          # m (reconstructed H at 6 deg)
      numerics.spacing: 0.02           # m
      run.t_end: 100.0                 # s
      output.interval: 0.5             # s
      output.checkpoint_every: 10.0    # s
  # The gate lifted ten times faster than in the experiments (3.75 m/s instead of 0.375 m/s).
  fast-gate-3.75:
    set:
      scene.gate.method: lift
      scene.gate.speed: 3.75           # m/s
      run.t_end: 20.0                  # s
  # The rest state (issue 32): a still tank under the experimental `extrapolated` boundary
  # treatment must not move. max_drift: no fluid particle further than 0.1 l0 from its start.
  still-water-tank-10s:
    base: ../cases/hydrostatic.yaml
    max_drift: 0.1
    set:
      numerics.boundary: extrapolated
      run.t_end: 10.0                  # s
  still-syrup-tank-100s:
    base: ../cases/hydrostatic.yaml
    max_drift: 0.1
    set:
      fluid.density: 1420.0            # kg/m^3
      fluid.viscosity: 350.0           # Pa s
      numerics.spacing: 0.02           # m (10 rows: 100 s in about 2 min)
      numerics.boundary: extrapolated
      run.t_end: 100.0                 # s
      output.interval: 1.0             # s
      output.checkpoint_every: 10.0    # s
