objects:
  - {name: cube, shape: box, size_mm: 50, mass_g: 14, note: "Table II: 50 mm, 14 g"}
  - {name: apple, shape: sphere, size_mm: 75, mass_g: 24, note: "Table II: 75 mm, 24 g (a sphere)"}
  - {name: sphere, shape: sphere, size_mm: 100, mass_g: 100, note: "Table II: 100 mm, 100 g"}
  - name: bottle
    shape: cylinder
    size_mm: 65
    length_mm: 160
    mass_g: 243
    note: "Table II: 160 mm, 243 g; diameter 65 mm [E]; rigid, water not simulated"
