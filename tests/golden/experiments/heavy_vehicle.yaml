# Golden: the truck corner (experiments/heavy_vehicle.yaml at smoke size).
name: g_heavy_vehicle
ga:
  population: 24
  generations: 12
  hv_samples: 20000
grid:
  n: 25
objectives:
  nodes: 1000
vehicle:
  unsprung_mass_kg: 500
  tire_stiffness_n_per_m: 1.75e6
  passive_ks_n_per_m: 400000
  passive_cs_ns_per_m: 30000
design_space:
  ks_n_per_m: [330000, 450000]
  cs_ns_per_m: [32000, 50000]
thresholds:
  source: model
  placement: class_bound
  mass_kg: 4500
courses:
  short:
    - {s0: 4.0e-6, speed_kmh: 80, duration_s: 10}
    - {s0: 256.0e-6, speed_kmh: 80, duration_s: 10}
sweep:
  mass_kg: [4500, 6750]
  course: [short]
  seed: [0, 1]
outputs:
  rrd_seeds: []
pneumatic:
  a1_m2: 8.042477193e-2
  a2_m2: 7.730752662e-2
  v1_dead_m3: 20.0e-3
  v2_dead_m3: 10.3e-3
  stroke_m: 0.25
  n: 1.4
  p_ambient_pa: 101325
  p_supply_pa: 1101325
  valving: flow
  load_holding: true
  supply_conductance_m3_per_s_pa: 1.0e-7
  exhaust_conductance_m3_per_s_pa: 1.0e-7
  transition_duration_s: 20
  ga:
    road_friendly: true
    nominal_mass_kg: 4500
