# kind: error
# expect: the quarter car has one corner and no rear axle
name: m
targets: [controllers]
controllers:
  baseline: passive
  laws:
    - {name: passive, law: passive, cs_ns_per_m: 3000}
  corner:
    stops:
      travel_m: [-0.08, 0.10]
      bump: {form: polynomial, k1_n_per_m: 1.0e5}
      rebound: {form: polynomial, k1_n_per_m: 1.0e5}
    rear_stops:
      travel_m: [-0.06, 0.09]
      bump: {form: polynomial, k1_n_per_m: 1.0e5}
      rebound: {form: polynomial, k1_n_per_m: 1.0e5}
