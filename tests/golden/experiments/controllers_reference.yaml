# Golden: the fixed-spring reference car (experiments/controllers_reference.yaml
# at smoke size): its own vehicle, box, time step and ISO road.
name: g_controllers_reference
ga:
  population: 24
  generations: 12
  hv_samples: 20000
grid:
  n: 25
objectives:
  nodes: 1000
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
    - {gd_n0: 256.0e-6, waviness: 2, band_cycles_per_m: [0.011, 2.83], speed_kmh: 72, duration_s: 10}
thresholds:
  mass_kg: 400
sweep:
  mass_kg: [400]
  course: [iso_256]
  seed: [0, 1, 2]
outputs:
  rrd_seeds: []
targets: [controllers]
controllers:
  baseline: passive_nominal
  ks_n_per_m: 20000
  damper_ns_per_m: [300, 3000]
  metrics: {settle_s: 2}
  laws:
    - {name: passive_nominal, law: passive, cs_ns_per_m: 1500}
    - {name: skyhook_on_off, law: skyhook_on_off}
    - {name: groundhook_on_off, law: groundhook_on_off}
    - {name: sh_add, law: sh_add, crossover_hz: 1.5}
    - {name: clipped_lqr, law: clipped_lqr, lqr: {q_accel: 1, q_tire: 1.0e5, q_stroke: 0, r: 1.0e-6}}
