# kind: error
# expect: 17.6 is outside the physical range 500 .. 100000000 of a stiffness in N/m (a value in kN/m?)
name: m
design_space:
  ks_n_per_m: [17.6, 35.2]
