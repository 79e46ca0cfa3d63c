# Optimise the index and middle fingers and the thumb's distal geometry for in-hand work with
# Ω = (1,2,3) on the folding palm. Values in the keys' own units (mm, deg, N·mm/rad).
variables:
  - {path: "fingers[index].phalanges[0].length_mm", min: 35, max: 55}
  - {path: "fingers[index].phalanges[1].length_mm", min: 25, max: 45}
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
  palm_servo_torque: true
  # The default palm springs (0.7 x 4 x 3, unloaded 60 deg) exceed the allowable stress when the
  # palm is closed (README: model section), so only the finger springs are checked here.
  spring_stress: fingers
  relations:
    - {left: "fingers[index].phalanges[1].length_mm", right: "fingers[index].phalanges[0].length_mm"}
    - {left: "fingers[middle].phalanges[1].length_mm", right: "fingers[middle].phalanges[0].length_mm"}
algorithm:
  global: GN_ISRES
  local: LN_COBYLA
  global_evaluations: 60
  local_evaluations: 30
  seed: 1
sampling:
  # 65536, not 16384: at 16384 postures an evaluation sees ~22 grasps of (1,2,3) and the search
  # fits its point set (optimize/README.md, "Out of sample"); at 65536 its gain holds out of sample.
  samples: 65536
  seed: 1
  replicates: 4
