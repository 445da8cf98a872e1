# kind: error
# expect: 0.5045 is outside the physical range 10 .. 100000 of a corner's sprung mass in kg (a mass in tonnes?)
name: m
sweep:
  mass_kg: [0.5045]
