# Golden: the full car's search and quality, correlated tracks, and its
# recording (experiments/full_car.yaml at smoke size).
name: g_full_car
objectives: {nodes: 400}
courses:
  short:
    - {s0: 16.0e-6, speed_kmh: 80, duration_s: 10}
sweep: {mass_kg: [504.5], course: [short], seed: [0]}
outputs: {rrd_seeds: [0]}
targets: [mdof_quality]
vehicle_model:
  kind: full_car
  coherence: {model: exponential, rho: 2.0}
  anti_roll_n_m_per_rad: [0, 50000]
  search: {methods: [nsga2, sobol], seeds: [1], population: 12, generations: 5}
  quality: {bounds_samples: 256, hv_samples: 2000}
