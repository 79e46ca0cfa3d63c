# In-hand rotation (Sec. III.C) against the thumb mount's orientation on the tripod example: how
# far into the palm's travel the tripod of the 65 mm and 75 mm spheres holds, and how much the
# object turns and moves by then.
#   foldhand study sweep examples/sweeps/inhand_thumb.yaml --out out/sweep/inhand_thumb
# Angles in degrees (the key says so). inhand_travel is 1 when the grasp holds over the whole
# travel, 0 when there is no grasp; rotation and translation are those of the last equilibrium
# (empty when there is no grasp). Each point runs two in-hand simulations; 9 points ≈ 17 s.
hand: ../hands/tripod_thumb.yaml
design: grid
parameters:
  - {path: "fingers[thumb].mount.rpy_deg[0]", min: 45, max: 75, steps: 3}
  - {path: "fingers[thumb].mount.rpy_deg[2]", min: -180, max: -150, steps: 3}
metrics:
  - {metric: inhand_travel, diameter_mm: 65, mass_g: 11}
  - {metric: inhand_rotation_deg, diameter_mm: 65, mass_g: 11}
  - {metric: inhand_translation_mm, diameter_mm: 65, mass_g: 11}
  - {metric: inhand_travel, diameter_mm: 75, mass_g: 24}
