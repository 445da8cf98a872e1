# Golden: laws on the nonlinear corner (experiments/real_damper.yaml's
# `real_damper` variant at smoke size): an asymmetric digressive damper,
# bump and rebound stops and a unilateral tyre, on a rough course on which
# the wheel leaves the road and the stops are met.
name: g_real_damper
courses:
  rough:
    - {s0: 256.0e-6, speed_kmh: 100, duration_s: 6}
    - {s0: 1024.0e-6, speed_kmh: 100, duration_s: 6}
sweep:
  course: [rough]
  seed: [0, 1, 2]
outputs:
  rrd_seeds: [0]
targets: [controllers]
controllers:
  baseline: passive
  metrics: {settle_s: 2}
  corner:
    stops:
      travel_m: [-0.08, 0.10]
      bump: {form: polynomial, k1_n_per_m: 5.0e4, k3_n_per_m3: 5.0e8}
      rebound: {form: table, deflection_m: [0, 0.01, 0.02, 0.04], force_n: [0, 2000, 8000, 40000]}
      damping_ns_per_m: 500
    tyre: unilateral
    damper:
      variable: continuous
      settings:
        - form: digressive
          rebound: {low_ns_per_m: 3800, high_ns_per_m: 1140, knee_m_per_s: 0.1}
          compression: {low_ns_per_m: 1270, high_ns_per_m: 380, knee_m_per_s: 0.1}
        - form: table
          velocity_m_per_s: [-1.0, -0.3, -0.1, 0.1, 0.3, 1.0]
          force_n: [-2200, -1150, -400, 1200, 2000, 4500]
  laws:
    - {name: passive, law: passive, cs_ns_per_m: 3000}
    - {name: sh_add, law: sh_add, crossover_hz: 1.5}
    - {name: skyhook_continuous, law: skyhook_continuous, c_sky_ns_per_m: 4000}
    - {name: clipped_lqr, law: clipped_lqr, lqr: {q_accel: 1, q_tire: 1.0e5, q_stroke: 0, r: 1.0e-6}}
