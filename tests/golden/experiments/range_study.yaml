# Golden: a zipped field sweep with pinned thresholds
# (experiments/range_study.yaml at smoke size).
name: g_range_study
ga:
  population: 24
  generations: 12
  hv_samples: 20000
grid:
  n: 25
objectives:
  nodes: 1000
thresholds:
  source: given
  values:
    - [19.790, 9.895, 4.947]
    - [16.176, 8.088, 4.044]
    - [14.954, 7.477, 3.739]
    - [12.045, 6.023, 3.011]
courses:
  short:
    - {s0: 4.0e-6, speed_kmh: 100, duration_s: 10}
    - {s0: 256.0e-6, speed_kmh: 100, duration_s: 10}
sweep:
  mass_kg: [504.5]
  course: [short]
  seed: [0, 1, 2]
  mode: zip
  names: [thesis_box, wide_cs, wide_ks]
  fields:
    design_space.cs_ns_per_m: [[1500, 4500], [870, 7800], [1500, 4500]]
    design_space.ks_n_per_m: [[17600, 35200], [17600, 35200], [12400, 49800]]
outputs:
  rrd_seeds: []
