# SH-ADD on every corner of the full car (bounce, pitch, roll, four
# wheels; the documented SUV of stages::vehicles::fullcar::FullCar::suv,
# its anti-roll bars at the lower end of their range, 0 N·m/rad) against
# the passive full car, on the thesis' three courses: the left tracks are
# the quarter car's roads of the same seeds, the right tracks drawn with
# the exponential coherence γ(n) = exp(-ρ n B), ρ = 2, the rear wheels on
# the front wheels' tracks a wheelbase later. Each corner's law is built
# for that corner's quarter car (its static share of the sprung mass, its
# wheel and tyre); the springs are the experiment's passive ks on every
# corner. The baseline is the passive entry at the thesis' passive damping
# (3000 N·s/m, the middle of the thesis' damper box), on the same roads
# seed by seed, so every improvement is paired. Metrics per corner, over
# the whole course after 10 s of settling.
name: full_car_laws
description: SH-ADD per corner on the full car against the passive full car on the thesis' courses.
sweep:
  course: [course1, course2, course3]
  seed: {count: 8}
outputs:
  rrd_seeds: [0]
targets: [controllers]
vehicle_model:
  kind: full_car
  coherence: {model: exponential, rho: 2.0}
  anti_roll_n_m_per_rad: [0, 50000]
controllers:
  baseline: passive
  metrics: {settle_s: 10}
  laws:
    - {name: passive_soft, law: passive, cs_ns_per_m: 1500}
    - {name: passive, law: passive, cs_ns_per_m: 3000}
    - {name: passive_hard, law: passive, cs_ns_per_m: 4500}
    - {name: sh_add, law: sh_add, crossover_hz: 1.5}
    - {name: wide_sh_add, law: sh_add, crossover_hz: 1.5, damper_ns_per_m: [300, 4500]}
