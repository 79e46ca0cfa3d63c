design: grid
parameters:
  - {path: "palm.layer_offset_d_mm", min: -1e308, max: 1e308, steps: 3}
metrics:
  - {metric: eta, config: [1, 2, 3], palm: folding}
