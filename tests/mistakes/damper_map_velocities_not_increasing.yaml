# kind: error
# expect: velocities must be strictly increasing
name: m
targets: [controllers]
controllers:
  baseline: passive
  laws:
    - {name: passive, law: passive, cs_ns_per_m: 3000}
  corner:
    damper:
      settings:
        - {form: table, velocity_m_per_s: [-0.5, -0.1, 0.3, 0.2], force_n: [-800, -200, 900, 1200]}
