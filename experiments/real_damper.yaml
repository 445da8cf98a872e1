# The controllers study on real hardware: the thesis car at 504.5 kg over
# the thesis' three courses, 8 road seeds, every law on the thesis' damper
# range, on three corners (controllers.corner, swept): the thesis' linear
# one (the `linear` variant: experiments/controllers.yaml's runs, value for
# value); bump and rebound stops with a tyre that leaves the road
# (`stops_tyre`); and those with an asymmetric digressive damper
# (`real_damper`). Every variant drives the same roads and seeds, so each
# law pairs seed by seed across the three (`susplab compare`).
#
# The damper: two settings, soft and hard, each digressive with rebound
# three times compression below a 0.1 m/s knee and slopes three tenths of
# the low-speed ones above it (the shape of a passenger-car damper with
# blow-off valves); each setting's equivalent linear coefficient at a
# 0.3 m/s stroke-velocity amplitude is the thesis range's end, 1500 and
# 4500 N·s/m, so the band matches the linear study's in dissipated energy
# per cycle. The valve is continuously variable between the two curves.
# The stops: a progressive polyurethane-like bump stop 0.08 m into
# compression, a stiffer rebound stop 0.10 m into extension, 500 N·s/m
# while engaged. The baseline is the passive car at 3000 N·s/m, the middle
# of the thesis' damper box, on this damper (the blend halfway between the
# settings).
name: real_damper
description: The controllers study on an asymmetric digressive damper with stops and a unilateral tyre.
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
  # Three corners on the same roads and seeds: the thesis' (linear damper,
  # no stops, bilateral tyre); the stops and the unilateral tyre with the
  # laws' own linear damper; and the real damper with them.
  fields:
    controllers.corner:
      - null
      - stops: &stops
          travel_m: [-0.08, 0.10]
          bump: {form: polynomial, k1_n_per_m: 5.0e4, k3_n_per_m3: 5.0e8}
          rebound: {form: polynomial, k1_n_per_m: 2.0e5, k3_n_per_m3: 1.0e9}
          damping_ns_per_m: 500
        tyre: unilateral
      - stops: *stops
        tyre: unilateral
        damper:
          variable: continuous
          reference_velocity_m_per_s: 0.3
          settings:
            - form: digressive
              rebound: {low_ns_per_m: 3800, high_ns_per_m: 1140, knee_m_per_s: 0.1}
              compression: {low_ns_per_m: 1270, high_ns_per_m: 380, knee_m_per_s: 0.1}
            - form: digressive
              rebound: {low_ns_per_m: 11400, high_ns_per_m: 3420, knee_m_per_s: 0.1}
              compression: {low_ns_per_m: 3800, high_ns_per_m: 1140, knee_m_per_s: 0.1}
  names: [linear, stops_tyre, real_damper]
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
