# The paper's four objects (Fig. 6, Table II) for `foldhand benchmark grasp --objects FILE`.
# shape: box (size_mm = edge), sphere (size_mm = diameter) or cylinder (size_mm = diameter,
# length_mm = length; it lies on the table, its axis across the fingers). mass_g in grams.
objects:
  - {name: cube, shape: box, size_mm: 50, mass_g: 14, note: "Table II: 50 mm, 14 g"}
  - {name: apple, shape: sphere, size_mm: 75, mass_g: 24, note: "Table II: 75 mm, 24 g (a sphere)"}
  - {name: sphere, shape: sphere, size_mm: 100, mass_g: 100, note: "Table II: 100 mm, 100 g"}
  # [E] diameter: the paper gives 160 mm and 243 g only; a 160 mm bottle holding that much
  # (about 330 ml with some water) is about 65 mm across. The water is not simulated.
  - name: bottle
    shape: cylinder
    size_mm: 65
    length_mm: 160
    mass_g: 243
    note: "Table II: 160 mm, 243 g; diameter 65 mm [E]; rigid, water not simulated"
