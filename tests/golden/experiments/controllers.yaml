# Golden: every law of a controllers section beside the lookup table, on
# the thesis car (experiments/controllers.yaml at smoke size).
name: g_controllers
ga:
  population: 24
  generations: 12
  hv_samples: 20000
grid:
  n: 25
objectives:
  nodes: 1000
courses:
  short:
    - {s0: 4.0e-6, speed_kmh: 100, duration_s: 10}
    - {s0: 256.0e-6, speed_kmh: 100, duration_s: 10}
sweep:
  mass_kg: [504.5]
  course: [short]
  seed: [0, 1, 2]
outputs:
  rrd_seeds: [0]
targets: [controllers]
controllers:
  baseline: passive
  metrics: {settle_s: 2}
  laws:
    - {name: passive, law: passive, cs_ns_per_m: 3000}
    - {name: lookup_table, law: lookup_table}
    - {name: lookup_skyhook, law: lookup_skyhook, c_sky_ns_per_m: 4000}
    - {name: skyhook_on_off, law: skyhook_on_off}
    - {name: skyhook_continuous, law: skyhook_continuous, c_sky_ns_per_m: 4000}
    - {name: groundhook_on_off, law: groundhook_on_off}
    - {name: hybrid, law: hybrid, gain_ns_per_m: 4000, alpha: 0.5}
    - {name: add, law: add}
    - {name: sh_add, law: sh_add, crossover_hz: 1.5}
    - {name: clipped_lqr, law: clipped_lqr, lqr: {q_accel: 1, q_tire: 1.0e5, q_stroke: 0, r: 1.0e-6}}
    - {name: wide_skyhook_on_off, law: skyhook_on_off, damper_ns_per_m: [300, 4500]}
