# A small experiment that runs in seconds: one sprung mass, one short
# two-segment course (smooth, then rough), two road seeds, a small GA and a
# coarse reference grid. It exercises every stage of the thesis pipeline.
name: quick
description: Smoke-sized run of the whole thesis pipeline.
courses:
  short:
    - {s0: 4.0e-6, speed_kmh: 100, duration_s: 30}
    - {s0: 256.0e-6, speed_kmh: 100, duration_s: 30}
ga:
  population: 24
  generations: 12
  hv_samples: 20000
grid:
  n: 25
objectives:
  nodes: 1000
sweep:
  mass_kg: [504.5]
  course: [short]
  seed: [0, 1]
outputs:
  rrd_seeds: [0]
acknowledge:
  - field: sweep.seed
    reason: a smoke test of every stage in seconds; its tables show means without intervals
