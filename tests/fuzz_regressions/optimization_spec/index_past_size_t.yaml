variables:
  - {path: "fingers[index].phalanges[666666666666666666666666666666666666666661].length_mm", min: 25, max: 45}
objective:
  - {metric: eta, config: [1, 2, 3], palm: folding, weight: 1}
