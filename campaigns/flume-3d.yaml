# The flume as it was built (issue 33): the thesis's syrup dam-break in 3D between side walls
# W = 0.30 m apart (half of it simulated, a free-slip symmetry plane at the centreline), beside
# the 2D model with the side-wall drag -nu kappa(h/W) u (scene.canal_width in 2D) and without it,
# 0 and 24 deg, instant and lifting gate, the semi-implicit pressure, 20 s, at l0 = 0.02 m (the
# first 12 cases) and 0.01 m (the 12 named *-fine).
# 24 cases, about 40 min on 2 cores (the four 3D cases at 0.01 m take about 15 min each on one
# core; the twelve at 0.02 m about 3 min in all); resumable:
#   make flume-3d
#   (./target/release/wcmps campaign campaigns/flume-3d.yaml --out runs/flume-3d, then
#    python -m wcmps_post flume3d runs/flume-3d --out report/flume-3d)
name: flume-3d
description: "3D flume (W = 0.30 m, half width) against 2D with and without side-wall drag: 0/24 deg x instant/lift x l0 = 0.02/0.01 m, semi-implicit, 20 s"
base: ../cases/thesis-dam-break.yaml
set:
  numerics.spacing: 0.02               # l0, m
  numerics.pressure: semi_implicit
  numerics.boundary: thesis
  run.t_end: 20.0                      # s
  output.interval: 0.1                 # s
  output.profile_times: [1.0, 5.0, 20.0]
  output.snapshot_every: 5.0           # s: the page renders the 3D flow at the last one
cases:
  s0-instant-3d:
    set: {scene.slope_deg: 0, scene.fill_depth: 0.258, scene.gate.method: instant, scene.dimensions: 3, scene.canal_width: 0.30, scene.symmetry: true}
  s0-instant-2d-drag:
    set: {scene.slope_deg: 0, scene.fill_depth: 0.258, scene.gate.method: instant, scene.canal_width: 0.30}
  s0-instant-2d:
    set: {scene.slope_deg: 0, scene.fill_depth: 0.258, scene.gate.method: instant}
  s0-lift-3d:
    set: {scene.slope_deg: 0, scene.fill_depth: 0.258, scene.gate.method: lift, scene.dimensions: 3, scene.canal_width: 0.30, scene.symmetry: true}
  s0-lift-2d-drag:
    set: {scene.slope_deg: 0, scene.fill_depth: 0.258, scene.gate.method: lift, scene.canal_width: 0.30}
  s0-lift-2d:
    set: {scene.slope_deg: 0, scene.fill_depth: 0.258, scene.gate.method: lift}
  s24-instant-3d:
    set: {scene.slope_deg: 24, scene.fill_depth: 0.372, scene.gate.method: instant, scene.dimensions: 3, scene.canal_width: 0.30, scene.symmetry: true}
  s24-instant-2d-drag:
    set: {scene.slope_deg: 24, scene.fill_depth: 0.372, scene.gate.method: instant, scene.canal_width: 0.30}
  s24-instant-2d:
    set: {scene.slope_deg: 24, scene.fill_depth: 0.372, scene.gate.method: instant}
  s24-lift-3d:
    set: {scene.slope_deg: 24, scene.fill_depth: 0.372, scene.gate.method: lift, scene.dimensions: 3, scene.canal_width: 0.30, scene.symmetry: true}
  s24-lift-2d-drag:
    set: {scene.slope_deg: 24, scene.fill_depth: 0.372, scene.gate.method: lift, scene.canal_width: 0.30}
  s24-lift-2d:
    set: {scene.slope_deg: 24, scene.fill_depth: 0.372, scene.gate.method: lift}

  s0-instant-3d-fine:
    set: {numerics.spacing: 0.01, scene.slope_deg: 0, scene.fill_depth: 0.258, scene.gate.method: instant, scene.dimensions: 3, scene.canal_width: 0.30, scene.symmetry: true}
  s0-instant-2d-drag-fine:
    set: {numerics.spacing: 0.01, scene.slope_deg: 0, scene.fill_depth: 0.258, scene.gate.method: instant, scene.canal_width: 0.30}
  s0-instant-2d-fine:
    set: {numerics.spacing: 0.01, scene.slope_deg: 0, scene.fill_depth: 0.258, scene.gate.method: instant}
  s0-lift-3d-fine:
    set: {numerics.spacing: 0.01, scene.slope_deg: 0, scene.fill_depth: 0.258, scene.gate.method: lift, scene.dimensions: 3, scene.canal_width: 0.30, scene.symmetry: true}
  s0-lift-2d-drag-fine:
    set: {numerics.spacing: 0.01, scene.slope_deg: 0, scene.fill_depth: 0.258, scene.gate.method: lift, scene.canal_width: 0.30}
  s0-lift-2d-fine:
    set: {numerics.spacing: 0.01, scene.slope_deg: 0, scene.fill_depth: 0.258, scene.gate.method: lift}
  s24-instant-3d-fine:
    set: {numerics.spacing: 0.01, scene.slope_deg: 24, scene.fill_depth: 0.372, scene.gate.method: instant, scene.dimensions: 3, scene.canal_width: 0.30, scene.symmetry: true}
  s24-instant-2d-drag-fine:
    set: {numerics.spacing: 0.01, scene.slope_deg: 24, scene.fill_depth: 0.372, scene.gate.method: instant, scene.canal_width: 0.30}
  s24-instant-2d-fine:
    set: {numerics.spacing: 0.01, scene.slope_deg: 24, scene.fill_depth: 0.372, scene.gate.method: instant}
  s24-lift-3d-fine:
    set: {numerics.spacing: 0.01, scene.slope_deg: 24, scene.fill_depth: 0.372, scene.gate.method: lift, scene.dimensions: 3, scene.canal_width: 0.30, scene.symmetry: true}
  s24-lift-2d-drag-fine:
    set: {numerics.spacing: 0.01, scene.slope_deg: 24, scene.fill_depth: 0.372, scene.gate.method: lift, scene.canal_width: 0.30}
  s24-lift-2d-fine:
    set: {numerics.spacing: 0.01, scene.slope_deg: 24, scene.fill_depth: 0.372, scene.gate.method: lift}
