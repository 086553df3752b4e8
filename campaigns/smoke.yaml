# Smoke campaign: four tiny, short dam-breaks (l0 = 0.04 m, 0.5 s), two slopes x two gates.
# Finishes in a few seconds; the tests run it end to end. Reconstructed geometry as in thesis.yaml.
name: smoke
description: "Tiny dam-breaks for the tests: l0 = 0.04 m, t_end 0.5 s, slopes 0 and 12 deg x gate instant|lift"
base: ../cases/thesis-dam-break.yaml
set:
  run.t_end: 0.5                       # s
  output.interval: 0.05                # s
  output.profile_times: [0.5]          # s
matrix:
  scene.slope_deg: [0, 12]
  scene.gate.method: [instant, lift]
  numerics.spacing: [0.04]
with:
  scene.slope_deg:
    0: { scene.fill_depth: 0.258 }
    12: { scene.fill_depth: 0.312 }
