hand: ../hands/tripod_thumb.yaml
design: grid
parameters:
  - name: bases_y_shift_mm
    shift:
      - "fingers[thumb].mount.position_mm[1]"
      - "fingers[index].mount.position_mm[1]"
      - "fingers[middle].mount.position_mm[1]"
      - "fingers[ring].mount.position_mm[1]"
      - "fingers[little].mount.position_mm[1]"
    min: -60
    max: 0
    steps: 3
  - {path: "fingers[thumb].base.axis[1]", min: 0, max: 1.7320508, steps: 4}
metrics:
  - {metric: inhand_travel, diameter_mm: 65, mass_g: 11}
  - {metric: inhand_rotation_deg, diameter_mm: 65, mass_g: 11}
  - {metric: inhand_translation_mm, diameter_mm: 65, mass_g: 11}
  - {metric: inhand_travel, diameter_mm: 75, mass_g: 24}
  - {metric: inhand_rotation_deg, diameter_mm: 75, mass_g: 24}
  - {metric: inhand_translation_mm, diameter_mm: 75, mass_g: 24}
  - {metric: inhand_travel, diameter_mm: 100, mass_g: 100}
