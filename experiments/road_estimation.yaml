# Road estimators under sensor noise, speed and load changes (past the
# thesis). One course whose class changes at known times, A → B → C → D →
# B → A (60 s per segment, 360 s), driven at 40, 70, 100 and 130 km/h, at
# two sprung masses (454.5 and 554.5 kg), on 4 road seeds. The designs and
# thresholds are the thesis pipeline's (three masses, 100 km/h, class
# bounds, Table 3-6 selection). Four sensor cases: ideal; white noise of
# 25 % and 50 % of the class-A signal RMS (the A design on the class-A mean
# road at the run's speed and mass); a MEMS part (150 µg/√Hz, 10 mg bias,
# 16 bits over ±16 g). Six estimators, each in closed loop (it switches
# the designs) and in open loop (the B design throughout).
#
# Sizes: 6 estimators × 4 sensors × 2 loops × 4 speeds × 2 masses × 4 seeds
# = 1,536 estimation runs of 360 s (553 million simulation steps); the
# open-loop check: 4 speeds × 2 masses × 4 designs × 4 seeds = 128
# stationary runs of 300 s; the thesis pipeline under it (GA at 3 masses,
# 12 evaluate runs on the same course at 100 km/h).
name: road_estimation
description: Road estimators (count rule, RMS corrected, spectral fit) under sensor faults, speeds and loads, closed and open loop.
ga:
  population: 100
  generations: 100
  seed: 1
grid:
  n: 200
courses:
  classes:
    - {s0: 4.0e-6, speed_kmh: 100, duration_s: 60}
    - {s0: 16.0e-6, speed_kmh: 100, duration_s: 60}
    - {s0: 64.0e-6, speed_kmh: 100, duration_s: 60}
    - {s0: 256.0e-6, speed_kmh: 100, duration_s: 60}
    - {s0: 16.0e-6, speed_kmh: 100, duration_s: 60}
    - {s0: 4.0e-6, speed_kmh: 100, duration_s: 60}
sweep:
  mass_kg: [454.5, 504.5, 554.5]
  course: [classes]
  seed: {count: 4}
outputs:
  rrd_seeds: []
targets: [estimation_summary, estimation_check, controllers]
estimation:
  courses: [classes]
  speeds_kmh: [40, 70, 100, 130]
  mass_kg: [454.5, 554.5]
  seeds: {count: 4}
  loops: [closed, open]
  open_loop_design: B
  baseline: thesis
  sensors:
    - {name: ideal}
    - {name: white25, noise_fraction_of_class_a: 0.25}
    - {name: white50, noise_fraction_of_class_a: 0.5}
    - {name: mems, noise_density_ug: 150, bias_mg: 10, bits: 16, range_g: 16}
  estimators:
    - {name: thesis, kind: count_rule}
    - {name: thesis_dwell, kind: count_rule, min_dwell_s: 15}
    - {name: rms, kind: rms_corrected}
    - {name: rms_hd, kind: rms_corrected, hysteresis: 0.25, min_dwell_s: 10}
    - {name: psd, kind: psd_fit}
    - {name: psd_hd, kind: psd_fit, hysteresis: 0.25, min_dwell_s: 10}
  check: {duration_s: 300, seeds: 4}
