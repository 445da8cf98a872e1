# kind: warning
# expect: thresholds are derived at 504.5 kg, a mass the sweep never runs
name: m
thresholds:
  mass_kg: 504.5
sweep:
  mass_kg: [380]

