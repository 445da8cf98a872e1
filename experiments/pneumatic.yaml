# The thesis car on the spring the thesis assumed: the dual-chamber
# pneumatic spring of thesis §1.4 in place of the linear, instantly
# switched ks. Everything of the thesis pipeline is `thesis.yaml`'s (same
# masses, courses, seeds, GA, selection and thresholds, so every thesis node
# is shared with it); the `pneumatic:` section adds the spring's pressure
# schedule for every selected design and mass, the flow-limited transitions
# between designs, the nonlinear time-domain runs of Tables 4-x with the
# deviation of each cell from the linear spring, and a sweep of the dead
# volumes. The spring is the documented set of
# `stages::pneumatic::DualChamberSpring::passenger_car` (ISO 15552
# 100/25 mm cylinder, 200 mm stroke, 6.7 L / 0.45 L dead volumes, n = 1.4,
# 1000 kPa gauge supply), the valves `Valves::reference_set` (ISO 6358,
# C = 2 dm³/(s·bar), b = 0.3) with load holding.
name: pneumatic
description: The thesis car on the dual-chamber pneumatic spring - pressure schedule, transitions, nonlinear Tables 4-x, volume sweep.
ga:
  population: 100
  generations: 100
  seed: 1
grid:
  n: 200
thresholds:
  source: model
  placement: class_bound
sweep:
  mass_kg: [454.5, 504.5, 554.5]
  course: [course1, course2, course3]
  seed: {count: 20}
outputs:
  rrd_seeds: [0]
pneumatic:
  a1_m2: 7.853981634e-3      # π (0.100 m)²/4
  a2_m2: 7.363107782e-3      # π ((0.100 m)² - (0.025 m)²)/4
  v1_dead_m3: 6.7e-3
  v2_dead_m3: 0.45e-3
  stroke_m: 0.2
  n: 1.4
  p_ambient_pa: 101325
  p_supply_pa: 1101325
  valving: flow
  load_holding: true
  # × 2 leaves the stiffest designs out of reach at the heavier masses: the
  # schedule reports them and those semi-active runs are not made.
  volume_factors: [0.9, 1.25, 2.0]
  # The GA with the spring's reach as a constraint, on the spring with
  # volumes × 2 (which cannot reach the stiffest designs of the box at the
  # heavier masses): one table designed at 504.5 kg that every load can
  # use, and one per load picked by the load estimate from the pressures.
  ga:
    volume_factor: 2.0
acknowledge:
  - field: design_space.ks_n_per_m
    reason: the dead-volume sweep's ×2 spring is meant to be too soft for part of the thesis box; the study reports those designs as unreachable, which is one of its findings
