# kind: error
# expect: looks swapped: write [bump, rebound]
name: m
targets: [controllers]
controllers:
  baseline: passive
  laws:
    - {name: passive, law: passive, cs_ns_per_m: 3000}
  corner:
    stops:
      travel_m: [0.08, -0.06]
      bump: {form: polynomial, k1_n_per_m: 1.0e5}
      rebound: {form: polynomial, k1_n_per_m: 1.0e5}
