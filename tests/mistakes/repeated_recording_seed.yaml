# kind: error
# expect: 0 repeats outputs.rrd_seeds[0]
name: m
outputs:
  rrd_seeds: [0, 0]
