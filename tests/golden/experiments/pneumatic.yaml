# Golden: the thesis car on the documented dual-chamber spring
# (experiments/pneumatic.yaml at smoke size), with the constrained GA and
# the mass-scheduled table.
name: g_pneumatic
ga:
  population: 24
  generations: 12
  hv_samples: 20000
grid:
  n: 25
objectives:
  nodes: 1000
thresholds:
  source: model
  placement: class_bound
courses:
  short:
    - {s0: 4.0e-6, speed_kmh: 100, duration_s: 10}
    - {s0: 256.0e-6, speed_kmh: 100, duration_s: 10}
sweep:
  mass_kg: [454.5, 554.5]
  course: [short]
  seed: [0, 1]
outputs:
  rrd_seeds: [0]
pneumatic:
  volume_factors: [1.25]
  ga:
    volume_factor: 2.0
