# kind: warning
# expect: 0.5 kg is not the sprung mass of one corner
name: m
sweep:
  mass_kg: [0.5]

