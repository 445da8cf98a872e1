# Golden: road estimators under noise, speeds and loops
# (experiments/road_estimation_reduced.yaml, smaller).
name: g_estimation
ga:
  population: 24
  generations: 12
  hv_samples: 20000
grid:
  n: 25
objectives:
  nodes: 1000
courses:
  classes:
    - {s0: 4.0e-6, speed_kmh: 100, duration_s: 15}
    - {s0: 64.0e-6, speed_kmh: 100, duration_s: 15}
    - {s0: 256.0e-6, speed_kmh: 100, duration_s: 15}
sweep:
  mass_kg: [504.5]
  course: [classes]
  seed: [0, 1]
outputs:
  rrd_seeds: []
targets: [estimation_summary, estimation_check, controllers]
estimation:
  speeds_kmh: [60, 100]
  loops: [closed, open]
  sensors:
    - {name: ideal}
    - {name: white50, noise_fraction_of_class_a: 0.5}
  estimators:
    - {name: thesis, kind: count_rule}
    - {name: rms_hd, kind: rms_corrected, hysteresis: 0.25, min_dwell_s: 10}
  check: {duration_s: 60, seeds: 2}
