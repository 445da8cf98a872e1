# The half car (bounce, pitch, front and rear wheel, the rear on the front's
# path a wheelbase later): the 4-variable design problem (front and rear ks,
# cs per wheel, the thesis' box per axle) searched by NSGA-II (one seed,
# 100 × 100) and by its quasi-random twin (scrambled Sobol', the same seed,
# 10 000 designs), both archives scored by hypervolume in objectives
# normalised by a 16 384-design Sobol' sample plus the box corners.
# Parameters: the documented SUV (stages::vehicles::fullcar::FullCar::suv,
# 2018 kg sprung; the half car is one side of it). Objectives on road class
# D (S0 = 256e-6 m³) at 100 km/h over 0.05-30 Hz.
# The lookup table on both axles: per-axle designs picked by the thesis'
# selection rules from the NSGA-II archive, per-axle thresholds; the road
# classified once on the front wheel (the rear switched a wheelbase later)
# or per axle, against the passive car on the thesis' three courses over
# the 20 road seeds of sweep.seed. The rear damper as a clipped LQR of
# the rear corner (springs classified once), without (rear_lqr) and with
# (preview) the front axle's road over the wheelbase as preview, paired
# with each other on the same roads (stages::vehicles::preview; the
# rear_lqr settings are the defaults, written out).
name: half_car
description: Half car, 4-variable design problem; NSGA-II against scrambled Sobol' at 10 000 evaluations.
targets: [mdof_quality, mdof_lookup]
vehicle_model:
  kind: half_car
  search:
    methods: [nsga2, sobol]
    seeds: [1]
    population: 100
    generations: 100
  quality:
    bounds_samples: 16384
    hv_samples: 200000
    reference: 1.1
  lookup:
    modes: [once, per_axle, rear_lqr, preview]
    record_seeds: [0]
    rear_lqr: {q_accel: 1, q_tire: 1.0e5, q_stroke: 0, r: 1.0e-6, damper_ns_per_m: [300, 4500], preview_points: 28}
