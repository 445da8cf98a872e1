# The full car (bounce, pitch, roll, four wheels, an anti-roll bar per
# axle) on the left and right tracks of one road with the exponential
# coherence γ(n) = exp(-ρ n B), ρ = 2: the 6-variable design problem (front
# and rear ks, cs per wheel and both bars in [0, 50 000] N·m/rad) with four
# objectives (comfort with pitch and roll, worst-wheel rattle and dynamic
# load, roll gradient). NSGA-II (10 seeds, 100 × 100 each) against scrambled
# Sobol' at 10 000 designs, scored by hypervolume in objectives normalised
# by a 16 384-design Sobol' sample plus the 64 box corners.
name: full_car_compare
description: Full car, 6-variable design problem; NSGA-II against scrambled Sobol' at 10 000 evaluations, 10 seeds.
targets: [mdof_quality]
vehicle_model:
  kind: full_car
  coherence: {model: exponential, rho: 2.0}
  anti_roll_n_m_per_rad: [0, 50000]
  search:
    methods: [nsga2, sobol]
    seeds: [1, 2, 3, 4, 5, 6, 7, 8, 9, 10]
    population: 100
    generations: 100
  quality:
    bounds_samples: 16384
    hv_samples: 200000
    reference: 1.1
