# In-hand rotation (Sec. III.C) on the tripod example against two unpublished choices at once:
# where the finger bases sit relative to the fan axis (all five moved along y, a shift) and the
# direction of the thumb's compliant base axis. The axis is written in the thumb's mount frame and
# normalised by the reader: (0, t, 1) tilts it from the mount's z (t = 0, the example) towards
# the palm normal, which it reaches at t = tan 60° = 1.732 (the mount's roll is 60°).
#   foldhand study sweep examples/sweeps/inhand_thumb_axis_fan.yaml --out out/sweep/thumb_axis_fan
# 12 points, ≈ 2.5 min of CPU (two shards on two cores: 87 s).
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
