# A reference case for the semi-active laws that others can reproduce: a
# fixed-spring quarter car (400 / 50 kg, spring 20 kN/m, tire 250 kN/m,
# damper 300-3000 N·s/m) on one ISO 8608 road, every law that exists on a
# fixed spring against the nominal passive damper, 8 road seeds. Ideal
# sensors and damper; integration and control at 2 kHz. No lookup table, so
# `targets` keeps the thesis' design stages out of the run.
name: controllers_reference
description: Semi-active laws on a fixed-spring reference quarter car, ISO 8608 road, 72 km/h.
vehicle:
  unsprung_mass_kg: 50
  tire_stiffness_n_per_m: 250000
  passive_ks_n_per_m: 20000
  passive_cs_ns_per_m: 1500
design_space:
  ks_n_per_m: [10000, 40000]
  cs_ns_per_m: [300, 3000]
simulation:
  dt_s: 0.0005
courses:
  iso_256:
    - {gd_n0: 256.0e-6, waviness: 2, band_cycles_per_m: [0.011, 2.83], speed_kmh: 72, duration_s: 200}
thresholds:
  mass_kg: 400
sweep:
  mass_kg: [400]
  course: [iso_256]
  seed: {count: 8}
outputs:
  rrd_seeds: [0]
targets: [controllers]
controllers:
  baseline: passive_nominal
  ks_n_per_m: 20000
  damper_ns_per_m: [300, 3000]
  metrics: {settle_s: 10}
  laws:
    - {name: passive_soft, law: passive, cs_ns_per_m: 300}
    - {name: passive_nominal, law: passive, cs_ns_per_m: 1500}
    - {name: passive_hard, law: passive, cs_ns_per_m: 3000}
    - {name: skyhook_on_off, law: skyhook_on_off}
    - {name: skyhook_continuous, law: skyhook_continuous, c_sky_ns_per_m: 2500}
    - {name: groundhook_on_off, law: groundhook_on_off}
    - {name: hybrid, law: hybrid, gain_ns_per_m: 2500, alpha: 0.5}
    - {name: add, law: add}
    - {name: sh_add, law: sh_add, crossover_hz: 1.5}
    - {name: clipped_lqr, law: clipped_lqr, lqr: {q_accel: 1, q_tire: 1.0e5, q_stroke: 0, r: 1.0e-6}}
