design: grid
parameters:
  - {path: "fingers[index].phalanges[0].length_mm", min: 35, max: 50, steps: 4}
  - {path: "palm.layer_offset_d_mm", min: 4, max: 7, steps: 3}
metrics:
  - {metric: eta, config: [0, 2metric:, 3], palm: folding}
  - {metric: mssv, config: [1, 2,= 3], palm: folding}
  - {metric: mvm, config: [1, 2, 3], palm: folding}
  - {metric: eta, config: [1, 2, 3], palm: adducted}
samples: 16384
seed: 1
