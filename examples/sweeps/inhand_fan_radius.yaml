# In-hand rotation (Sec. III.C) against the fan's radius on the tripod example: every finger base
# moved along y towards the palm's fan axis (shorter metacarpal frames; the axis is at y = 0, the
# bases of index and middle at 86 and 88 mm in the example). The paper does not publish where the
# bases sit; the fan turns the thumb and index frames about that axis, so the shorter the frames,
# the less the palm carries the sphere sideways. How far into the palm's travel the tripod holds
# and how much the sphere turns and moves by then.
#   foldhand study sweep examples/sweeps/inhand_fan_radius.yaml --out out/sweep/inhand_fan_radius
# 13 points, two in-hand simulations with a grasp and one without each: ≈ 2.3 min of CPU (two
# shards on two cores: 75 s).
# From −100 mm on, the bases lie behind the fan axis: no palm is built so, but it shows where the
# sphere must sit for the tripod to hold (model/inhand/README.md).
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
    min: -120
    max: 0
    steps: 13
metrics:
  - {metric: inhand_travel, diameter_mm: 65, mass_g: 11}
  - {metric: inhand_rotation_deg, diameter_mm: 65, mass_g: 11}
  - {metric: inhand_translation_mm, diameter_mm: 65, mass_g: 11}
  - {metric: inhand_travel, diameter_mm: 75, mass_g: 24}
  - {metric: inhand_rotation_deg, diameter_mm: 75, mass_g: 24}
  - {metric: inhand_translation_mm, diameter_mm: 75, mass_g: 24}
  - {metric: inhand_travel, diameter_mm: 100, mass_g: 100}
