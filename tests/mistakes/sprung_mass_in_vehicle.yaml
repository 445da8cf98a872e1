# kind: error
# expect: the sprung mass is set by `sweep.mass_kg`
name: m
vehicle:
  sprung_mass_kg: 380

