# kind: error
# expect: 0 is outside the physical range 1 .. 1000000000000 of a limit in simulated seconds
name: m
limits:
  simulated_s: 0
