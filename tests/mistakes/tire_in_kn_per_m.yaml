# kind: error
# expect: 170 is outside the physical range 10000 .. 100000000 of a tire's stiffness in N/m (a value in kN/m?)
name: m
vehicle:
  tire_stiffness_n_per_m: 170
