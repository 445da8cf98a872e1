# kind: error
# expect: the half_car runs its lookup table without a stiffness lag
name: m
controller:
  stiffness_lag_s: 2.0
vehicle_model:
  kind: half_car
  lookup:
    modes: [once]
