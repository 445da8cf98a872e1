# kind: error
# expect: seed 99 is not a road seed of sweep.seed, so nothing would be recorded
name: m
sweep:
  seed: {count: 4}
outputs:
  rrd_seeds: [99]
