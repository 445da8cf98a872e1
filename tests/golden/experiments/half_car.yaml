# Golden: the half car's search, quality, lookup table on both axles and
# the rear preview law (experiments/half_car.yaml at smoke size).
name: g_half_car
objectives: {nodes: 400}
courses:
  short:
    - {s0: 4.0e-6, speed_kmh: 100, duration_s: 10}
    - {s0: 256.0e-6, speed_kmh: 60, duration_s: 10}
sweep: {mass_kg: [504.5], course: [short], seed: [0, 1, 2]}
targets: [mdof_quality, mdof_lookup]
vehicle_model:
  kind: half_car
  search: {methods: [nsga2, sobol], seeds: [1], population: 12, generations: 5}
  quality: {bounds_samples: 256, hv_samples: 2000}
  lookup:
    modes: [once, per_axle, rear_lqr, preview]
    record_seeds: [0]
