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
