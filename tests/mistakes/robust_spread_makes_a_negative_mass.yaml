# kind: error
# expect: this spread takes the sprung mass from 504.5 kg down to -295.5 kg
name: m
sweep:
  mass_kg: [504.5]
robust:
  mass_kg: 504.5
  stochastic:
    ms: {normal: {sd: 200}}
