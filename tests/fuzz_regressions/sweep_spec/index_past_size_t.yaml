design: grid
parameters:
  - {path: "fingers[index].phalanges[184467440737095516150].length_mm", min: 35, max: 50, steps: 4}
metrics:
  - {metric: eta, config: [1, 2, 3], palm: folding}
