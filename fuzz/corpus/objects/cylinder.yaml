objects:
  - {name: b, shape: cylinder, size_mm: 65, length_mm: 160, mass_g: 243}
