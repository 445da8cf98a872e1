# The thesis' lookup table against the semi-active laws a reviewer expects,
# on the thesis car at 504.5 kg over the thesis' three courses, 8 road seeds.
# Every law runs on the thesis' damper range (1500-4500 N·s/m, the design
# space) and again on a wider one (300-4500 N·s/m); the baseline is the
# thesis' passive car (26.4 kN/m, 3000 N·s/m). The lookup table is today's
# (designs of Table 3-6 and thresholds from the three-mass pipeline), so the
# GA runs at the three masses; the laws run at 504.5 kg.
name: controllers
description: Lookup table against skyhook, groundhook, hybrid, ADD, SH-ADD and clipped LQR on the thesis car.
ga:
  population: 100
  generations: 100
  seed: 1
grid:
  n: 200
sweep:
  mass_kg: [454.5, 504.5, 554.5]
  course: [course1, course2, course3]
  seed: {count: 8}
outputs:
  rrd_seeds: [0]
targets: [controllers]
controllers:
  baseline: passive
  mass_kg: [504.5]
  metrics: {settle_s: 10}
  laws:
    - {name: passive_soft, law: passive, cs_ns_per_m: 1500}
    - {name: passive, law: passive, cs_ns_per_m: 3000}
    - {name: passive_hard, law: passive, cs_ns_per_m: 4500}
    - {name: lookup_table, law: lookup_table}
    - {name: lookup_skyhook, law: lookup_skyhook, c_sky_ns_per_m: 4000}
    - {name: skyhook_on_off, law: skyhook_on_off}
    - {name: skyhook_continuous, law: skyhook_continuous, c_sky_ns_per_m: 4000}
    - {name: groundhook_on_off, law: groundhook_on_off}
    - {name: hybrid, law: hybrid, gain_ns_per_m: 4000, alpha: 0.5}
    - {name: add, law: add}
    - {name: sh_add, law: sh_add, crossover_hz: 1.5}
    - {name: clipped_lqr, law: clipped_lqr, lqr: {q_accel: 1, q_tire: 1.0e5, q_stroke: 0, r: 1.0e-6}}
    - {name: wide_lookup_skyhook, law: lookup_skyhook, c_sky_ns_per_m: 4000, damper_ns_per_m: [300, 4500]}
    - {name: wide_skyhook_on_off, law: skyhook_on_off, damper_ns_per_m: [300, 4500]}
    - {name: wide_skyhook_continuous, law: skyhook_continuous, c_sky_ns_per_m: 4000, damper_ns_per_m: [300, 4500]}
    - {name: wide_groundhook_on_off, law: groundhook_on_off, damper_ns_per_m: [300, 4500]}
    - {name: wide_hybrid, law: hybrid, gain_ns_per_m: 4000, alpha: 0.5, damper_ns_per_m: [300, 4500]}
    - {name: wide_add, law: add, damper_ns_per_m: [300, 4500]}
    - {name: wide_sh_add, law: sh_add, crossover_hz: 1.5, damper_ns_per_m: [300, 4500]}
    - {name: wide_clipped_lqr, law: clipped_lqr, lqr: {q_accel: 1, q_tire: 1.0e5, q_stroke: 0, r: 1.0e-6}, damper_ns_per_m: [300, 4500]}
