# kind: error
# expect: the passive car's body mode at 90000 kg is 0.080 Hz, outside 0.1 .. 50 Hz
name: m
sweep:
  mass_kg: [90000]
