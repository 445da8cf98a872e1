# Golden: laws per corner on the full car with the nonlinear corner on every
# wheel (a digressive damper map, stops, the unilateral tyre).
name: g_full_car_corner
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
  corner:
    stops:
      travel_m: [-0.03, 0.03]
      bump: {form: polynomial, k1_n_per_m: 5.0e4, k3_n_per_m3: 5.0e8}
      rebound: {form: polynomial, k1_n_per_m: 2.0e5, k3_n_per_m3: 1.0e9}
    tyre: unilateral
    damper:
      settings:
        - form: digressive
          rebound: {low_ns_per_m: 3800, high_ns_per_m: 1140, knee_m_per_s: 0.1}
          compression: {low_ns_per_m: 1270, high_ns_per_m: 380, knee_m_per_s: 0.1}
        - form: digressive
          rebound: {low_ns_per_m: 11400, high_ns_per_m: 3420, knee_m_per_s: 0.1}
          compression: {low_ns_per_m: 3800, high_ns_per_m: 1140, knee_m_per_s: 0.1}
