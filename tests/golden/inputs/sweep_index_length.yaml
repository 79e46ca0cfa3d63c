# Golden input (tests/golden/README.md): examples/sweeps/index_length.yaml with 4096 postures per
# analysis instead of 16384, so that the 12 points take about two seconds.
# Index finger proximal phalanx length against the palm's layer offset d: how η and MSSV of the
# index-thumb-middle grasp (1,2,3) with the folding palm respond.
#   foldhand study sweep examples/sweeps/index_length.yaml --out out/sweep/index_length
# Values are in the unit the key names (mm here). Design and outputs: studies/README.md.
# 12 points × (one fold table, since d changes the palm, + 2 grasp analyses) ≈ 1.7 s CPU a point,
# ~20 s CPU in all; about 60 % of a point is the serial fold table, so on 2 cores two shard
# processes (--threads 1) beat one process with --threads 2.
design: grid
parameters:
  - {path: "fingers[index].phalanges[0].length_mm", min: 35, max: 50, steps: 4}
  - {path: "palm.layer_offset_d_mm", min: 4, max: 7, steps: 3}
metrics:
  - {metric: eta, config: [1, 2, 3], palm: folding}
  - {metric: mssv, config: [1, 2, 3], palm: folding}
  - {metric: mvm, config: [1, 2, 3], palm: folding}
  - {metric: eta, config: [1, 2, 3], palm: adducted}
samples: 4096   # grasp postures per (Ω, palm) analysis (the example: 16384)
seed: 1
