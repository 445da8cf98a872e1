# kind: error
# expect: `sweep.seed` must be a list of seeds
name: m
sweep:
  seed: lots

