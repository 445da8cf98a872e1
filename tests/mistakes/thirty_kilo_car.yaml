# kind: warning
# expect: 30 kg is not the sprung mass of one corner
name: m
sweep:
  mass_kg: [30]
