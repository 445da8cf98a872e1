# kind: error
# expect: is not a finite number
name: m
targets: [controllers]
controllers:
  baseline: passive
  laws:
    - {name: passive, law: passive, cs_ns_per_m: 3000}
  corner:
    damper:
      settings:
        - {form: table, velocity_m_per_s: [-0.5, -0.1, 0.1, 0.5], force_n: [-800, .nan, 300, 1200]}
