# Sound speed and side-wall friction (issue 9, report items): the thesis's instant-gate dam-breaks
# on 0 deg and 24 deg at l0 = 0.02 m to 20 s.
#   - c0 at 7, 14 and 28 m/s and the default (10 sqrt(g H): 15.9 m/s at 0 deg, 19.1 m/s at 24 deg;
#     at 0 deg the default stands in for the 14 m/s case, so no separate c0-14 case there): the fronts, the
#     compression of the fluid column (fluid_volume against t = 0) and the time step each c0 allows.
#   - side-wall friction on the default-c0 case: scene.canal_width = 0.30 m, the canal width
#     RECONSTRUCTED in study.md (the thesis's Table 4-1 is lost), drag -nu kappa(h/W) u with kappa
#     from the local depth h (exact uniform flux of an open rectangular channel, physics.md 5.8).
# A `cases:` list: each case is the base with the campaign's `set:` and then its own.
# About 3-4 min on 2 cores:
#   nice ./target/release/wcmps campaign campaigns/c0-friction.yaml --out runs/c0-friction
#   make report CAMPAIGN=runs/c0-friction REPORT=report/c0-friction
name: c0-friction
description: "c0 at 7, 14, 28 m/s and the default, and side-wall friction (W = 0.30 m, reconstructed), 0 and 24 deg instant gate, l0 = 0.02 m, 20 s"
base: ../cases/thesis-dam-break.yaml
set:
  numerics.spacing: 0.02               # m
  run.t_end: 20.0                      # s
  scene.gate.method: instant
  output.interval: 0.1                 # s
  output.profile_times: [0.5, 20.0]    # s
cases:
  s0-c0-7:
    set: {numerics.c0: 7.0}
  s0-c0-default:                        # 10 sqrt(g 0.258) = 15.9 m/s
    set: {}
  s0-c0-28:
    set: {numerics.c0: 28.0}
  s0-wall-0.30:
    set: {scene.canal_width: 0.30}     # m, reconstructed
  s24-c0-7:
    set: {scene.slope_deg: 24, scene.fill_depth: 0.372, numerics.c0: 7.0}
  s24-c0-14:
    set: {scene.slope_deg: 24, scene.fill_depth: 0.372, numerics.c0: 14.0}
  s24-c0-default:                       # 10 sqrt(g 0.372) = 19.1 m/s
    set: {scene.slope_deg: 24, scene.fill_depth: 0.372}
  s24-c0-28:
    set: {scene.slope_deg: 24, scene.fill_depth: 0.372, numerics.c0: 28.0}
  s24-wall-0.30:
    set: {scene.slope_deg: 24, scene.fill_depth: 0.372, scene.canal_width: 0.30}
