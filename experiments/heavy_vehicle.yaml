# The heavy vehicle the dual-chamber spring was made for: one truck corner,
# sprung 4,500 kg nominal with laden / unladen ±50 % (2,250, 4,500 and
# 6,750 kg), unsprung 500 kg, tyre 1.75 MN/m, passive spring 400 kN/m. The
# passive damper, 30 kN·s/m, gives the body mode (2-DOF eigenvalues) a
# damping ratio of 0.213 and a frequency of 1.13 Hz at maximum load, so the
# passive baseline meets the road-friendly criteria of EU Directive
# 96/53/EC Annex II (≤ 2.0 Hz, ≥ 20 %); a 17 kN·s/m damper gives 0.12. The
# design box, ks 330-450 kN/m and cs 32-50 kN·s/m, is one in which every
# design meets both at maximum load (the corner ks 450 kN/m, cs 32 kN·s/m
# has ζ = 0.204, 1.18 Hz) and which the truck spring reaches at all three
# loads. The GA, selection, thresholds (derived at the nominal 4,500 kg) and
# the lookup table are the thesis pipeline's, on the thesis' courses and
# seeds, so the improvements over passive stand beside the passenger car's.
# The spring is `stages::pneumatic::DualChamberSpring::truck_corner`
# (ISO 15552 320/63 mm cylinder, 250 mm stroke, dead volumes 20 L / 10.3 L,
# n = 1.4, 1000 kPa gauge supply); the valves are five times the passenger
# car's (C = 10 dm³/(s·bar), b = 0.3) for the 30 L of air.
name: heavy_vehicle
description: Truck corner (2,250-6,750 kg) on the dual-chamber pneumatic spring, road-friendly passive baseline and design box.
vehicle:
  unsprung_mass_kg: 500
  tire_stiffness_n_per_m: 1.75e6
  passive_ks_n_per_m: 400000
  passive_cs_ns_per_m: 30000
design_space:
  ks_n_per_m: [330000, 450000]
  cs_ns_per_m: [32000, 50000]
ga:
  population: 100
  generations: 100
  seed: 1
grid:
  n: 200
thresholds:
  source: model
  placement: class_bound
  mass_kg: 4500
sweep:
  mass_kg: [2250, 4500, 6750]
  course: [course1, course2, course3]
  seed: {count: 20}
outputs:
  rrd_seeds: [0]
pneumatic:
  a1_m2: 8.042477193e-2      # π (0.320 m)²/4
  a2_m2: 7.730752662e-2      # π ((0.320 m)² - (0.063 m)²)/4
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
  # The GA with the spring's reach and the road-friendly body mode (at the
  # heaviest load each table serves) as constraints: one table designed at
  # 4,500 kg for every load, and one per load picked by the load estimate
  # from the chamber pressures at rest.
  ga:
    road_friendly: true
    nominal_mass_kg: 4500
