# kind: error
# expect: is harder than the stiffer setting 1
name: m
targets: [controllers]
controllers:
  baseline: passive
  laws:
    - {name: passive, law: passive, cs_ns_per_m: 3000}
  corner:
    damper:
      settings:
        - {form: linear, c_ns_per_m: 2000}
        - form: digressive
          rebound: {low_ns_per_m: 6000, high_ns_per_m: 1000, knee_m_per_s: 0.1}
          compression: {low_ns_per_m: 2000, high_ns_per_m: 500, knee_m_per_s: 0.1}
