# The thesis study with and without side-wall friction (issue 14 part 5): the ten cases of
# campaigns/thesis-semi-implicit.yaml (semi-implicit pressure, l0 = 0.01 m, 20 s), each as the
# thesis's 2D model (no side walls) and with scene.canal_width = 0.30 m, the flume's width
# (reconstructed, shared/reference/study.md): the drag -nu kappa(h/W) u at the local depth h. The
# report's side-wall friction section pairs each case with its twin. The semi-implicit scheme keeps
# it to about 6 min on 2 cores; put numerics.pressure: weakly_compressible under `set:` for the
# thesis's scheme (about 35 min). A `cases:` list, because a matrix axis cannot leave a key unset.
#
# Run with `wcmps campaign campaigns/thesis-friction.yaml --out runs/thesis-friction`, then
# `make report CAMPAIGN=runs/thesis-friction REPORT=report/thesis-friction`.
name: thesis-friction
description: "Side-wall friction off and on (W = 0.30 m, reconstructed): the ten thesis cases, semi-implicit pressure, l0 = 0.01 m, 20 s"
base: ../cases/thesis-dam-break.yaml
set:
  run.t_end: 20.0                      # s
  numerics.pressure: semi_implicit     # PPE by CG; implicit viscosity follows; dt = min(flow, 0.1 sqrt(l0/g))
  scene.reservoir_length: 0.51         # L, m (reconstructed)
  scene.reconstructed_geometry: true
  scene.note: "L = 0.51 m, W = 0.30 m, q = 0.1317 m^2 (56.1 kg filled to 0.258 m on the horizontal bed), H = h0 + (L/2) tan(alpha): reconstructed (study.md, from Ancey, Cochard & Andreini 2009 as re-used by NEREUS_CFD and REEF3D); the thesis's tables are lost"
  output.interval: 0.1                 # s between rows of series.csv
  output.profile_times: [0.5, 1.0, 5.0, 10.0, 20.0]   # s; the thesis shows 0.5 s and 20 s
  output.snapshot_every: 0.5           # s: VTK snapshots (snapshots/*.vtu, snapshots.pvd)
  output.checkpoint_every: 1.0         # s simulated (a few s of wall time at l0 = 0.01 m): a
                                       # killed campaign loses at most that much of each case
  numerics.spacing: 0.01               # l0, m (the thesis's)
cases:
  slope-0-gate-instant:
    set: {scene.slope_deg: 0, scene.fill_depth: 0.258, scene.gate.method: instant}
  slope-0-gate-instant-wall-0.30:
    set: {scene.slope_deg: 0, scene.fill_depth: 0.258, scene.gate.method: instant, scene.canal_width: 0.30}
  slope-0-gate-lift:
    set: {scene.slope_deg: 0, scene.fill_depth: 0.258, scene.gate.method: lift}
  slope-0-gate-lift-wall-0.30:
    set: {scene.slope_deg: 0, scene.fill_depth: 0.258, scene.gate.method: lift, scene.canal_width: 0.30}
  slope-6-gate-instant:
    set: {scene.slope_deg: 6, scene.fill_depth: 0.285, scene.gate.method: instant}
  slope-6-gate-instant-wall-0.30:
    set: {scene.slope_deg: 6, scene.fill_depth: 0.285, scene.gate.method: instant, scene.canal_width: 0.30}
  slope-6-gate-lift:
    set: {scene.slope_deg: 6, scene.fill_depth: 0.285, scene.gate.method: lift}
  slope-6-gate-lift-wall-0.30:
    set: {scene.slope_deg: 6, scene.fill_depth: 0.285, scene.gate.method: lift, scene.canal_width: 0.30}
  slope-12-gate-instant:
    set: {scene.slope_deg: 12, scene.fill_depth: 0.312, scene.gate.method: instant}
  slope-12-gate-instant-wall-0.30:
    set: {scene.slope_deg: 12, scene.fill_depth: 0.312, scene.gate.method: instant, scene.canal_width: 0.30}
  slope-12-gate-lift:
    set: {scene.slope_deg: 12, scene.fill_depth: 0.312, scene.gate.method: lift}
  slope-12-gate-lift-wall-0.30:
    set: {scene.slope_deg: 12, scene.fill_depth: 0.312, scene.gate.method: lift, scene.canal_width: 0.30}
  slope-18-gate-instant:
    set: {scene.slope_deg: 18, scene.fill_depth: 0.341, scene.gate.method: instant}
  slope-18-gate-instant-wall-0.30:
    set: {scene.slope_deg: 18, scene.fill_depth: 0.341, scene.gate.method: instant, scene.canal_width: 0.30}
  slope-18-gate-lift:
    set: {scene.slope_deg: 18, scene.fill_depth: 0.341, scene.gate.method: lift}
  slope-18-gate-lift-wall-0.30:
    set: {scene.slope_deg: 18, scene.fill_depth: 0.341, scene.gate.method: lift, scene.canal_width: 0.30}
  slope-24-gate-instant:
    set: {scene.slope_deg: 24, scene.fill_depth: 0.372, scene.gate.method: instant}
  slope-24-gate-instant-wall-0.30:
    set: {scene.slope_deg: 24, scene.fill_depth: 0.372, scene.gate.method: instant, scene.canal_width: 0.30}
  slope-24-gate-lift:
    set: {scene.slope_deg: 24, scene.fill_depth: 0.372, scene.gate.method: lift}
  slope-24-gate-lift-wall-0.30:
    set: {scene.slope_deg: 24, scene.fill_depth: 0.372, scene.gate.method: lift, scene.canal_width: 0.30}
