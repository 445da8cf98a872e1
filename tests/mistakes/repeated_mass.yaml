# kind: error
# expect: 504.5 repeats sweep.mass_kg[0]
name: m
sweep:
  mass_kg: [504.5, 504.5]
