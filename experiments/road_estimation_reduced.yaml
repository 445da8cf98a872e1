# The reduced road-estimation benchmark the test suite runs (see
# road_estimation.yaml for the full study): the quick experiment's small GA
# at the two masses, one course A → B → C → D → B (25 s per segment), 40 and
# 100 km/h, 2 seeds, an ideal sensor and white noise of 50 % of the
# class-A signal RMS, the thesis' count rule and rms_corrected with
# hysteresis and dwell, closed and open loop.
#
# Sizes: 2 estimators × 2 sensors × 2 loops × 2 speeds × 2 masses × 2 seeds
# = 64 estimation runs of 125 s; the check: 2 speeds × 2 masses × 4 designs
# × 2 seeds = 32 stationary runs of 150 s; 4 evaluate runs at 100 km/h.
name: road_estimation_reduced
description: Reduced road-estimation benchmark (test suite).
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
    - {s0: 4.0e-6, speed_kmh: 100, duration_s: 25}
    - {s0: 16.0e-6, speed_kmh: 100, duration_s: 25}
    - {s0: 64.0e-6, speed_kmh: 100, duration_s: 25}
    - {s0: 256.0e-6, speed_kmh: 100, duration_s: 25}
    - {s0: 16.0e-6, speed_kmh: 100, duration_s: 25}
sweep:
  mass_kg: [454.5, 554.5]
  course: [classes]
  seed: [0, 1]
outputs:
  rrd_seeds: []
targets: [estimation_summary, estimation_check, controllers]
estimation:
  speeds_kmh: [40, 100]
  loops: [closed, open]
  sensors:
    - {name: ideal}
    - {name: white50, noise_fraction_of_class_a: 0.5}
  estimators:
    - {name: thesis, kind: count_rule}
    - {name: rms_hd, kind: rms_corrected, hysteresis: 0.25, min_dwell_s: 10}
  check: {duration_s: 150, seeds: 2}
acknowledge:
  - field: thresholds.mass_kg
    reason: as in the full study (road_estimation.yaml), the thresholds are derived at the thesis' middle mass, 504.5 kg; this reduced benchmark runs only the two outer masses, so both run off the derivation mass, as the full study's outer masses do
  - field: sweep.seed
    reason: the suite's reduced benchmark; the full study (road_estimation.yaml) runs enough seeds for intervals
