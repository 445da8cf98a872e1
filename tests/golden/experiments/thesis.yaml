# Golden: the thesis pipeline (every stage from road to report) at smoke
# size, three road seeds so that the intervals exist.
name: g_thesis
ga:
  population: 24
  generations: 12
  hv_samples: 20000
grid:
  n: 25
objectives:
  nodes: 1000
courses:
  short:
    - {s0: 4.0e-6, speed_kmh: 100, duration_s: 10}
    - {s0: 256.0e-6, speed_kmh: 100, duration_s: 10}
sweep:
  mass_kg: [454.5, 504.5]
  course: [short]
  seed: [0, 1, 2]
outputs:
  rrd_seeds: [0]
