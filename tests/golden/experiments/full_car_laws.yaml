# Golden: laws per corner on the full car against the passive full car
# (experiments/full_car_laws.yaml at smoke size).
name: g_full_car_laws
courses:
  short:
    - {s0: 4.0e-6, speed_kmh: 100, duration_s: 10}
    - {s0: 256.0e-6, speed_kmh: 100, duration_s: 10}
sweep:
  course: [short]
  seed: [0, 1, 2]
outputs:
  rrd_seeds: [0]
targets: [controllers]
vehicle_model:
  kind: full_car
  coherence: {model: exponential, rho: 2.0}
controllers:
  baseline: passive
  metrics: {settle_s: 2}
  laws:
    - {name: passive, law: passive, cs_ns_per_m: 3000}
    - {name: sh_add, law: sh_add, crossover_hz: 1.5}
    - {name: skyhook_on_off, law: skyhook_on_off}
