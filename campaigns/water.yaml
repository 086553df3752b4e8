# Water dam-break (Koshizuka & Oka 1996 / Martin & Moyce 1952) at three particle spacings, to see how
# the surge front moves with l0. 0.0073 m is Koshizuka & Oka's (the thesis's 1340 particles).
name: water
description: "Water column a = 0.146 m, 2a high, tank 4a; l0 = 0.0146, 0.0073, 0.00365 m; 0.4 s"
base: ../cases/water-dam-break.yaml
matrix:
  numerics.spacing: [0.0146, 0.0073, 0.00365]   # l0, m: a/10, a/20, a/40
