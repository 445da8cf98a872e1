# kind: error
# expect: 0 repeats sweep.seed[0]
name: m
sweep:
  seed: [0, 0]
