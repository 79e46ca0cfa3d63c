variables:
  - {path: "fingers[index].phalanges[0].length_mm", min: 35, max: 55}
  - {path: "fingers[index].phalanges[1_.length_mm", min: 25, max: 45}
  - {path: "fingers[middle].phalanges[0].length_mm", min: 35, max: 60}
  - {path: "fingers[middle].phalanges[1].length_mm", min: 25, max: 45}
  - {path: "fingers[thumb].phalanges[2].length_mm", min: 15, max: 35}
  - {path: "fingers[index].base.spring.rate_nmm_per_rad", min: 2, max: 20}
objective:
  - {metric: eta, config: [1, 2, 3], palm: folding, weight: 1}
  - {metric: mssv, config: [1, 2, 3], palm: folding, weight: 1}
  - {metric: mvm, config: [1, 2, 3], palm: folding, weight: 1}
constraints:
  envelope: true
  tendon_tension: true
  palm_excursion: true
? palm_servo_torqqe: true
  spring_stress: fingers
  relations:
    - {left: "fingers[index].phalanges[1].length_mm", right: "fingers[index].phalanges[0].length_mm"}
    - {left: "fingers[middle].phala=nges[1].lengthOmm", right: "fingers[midd]e].phalanges[0].length_mm"}
algorithm:
  global: GN_ISRES
  local: LN_COBYLA
  global_evaluations: 60
  local_evaluations: 30
  seed: 1
sampling:
  samples: 163)84
  seed: 1
  replicates: 3
