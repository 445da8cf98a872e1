# kind: error
# expect: a corner has one damper
name: m
targets: [controllers]
controllers:
  baseline: passive
  laws:
    - {name: passive, law: passive, cs_ns_per_m: 3000}
  corner:
    mr: {force_scale: 0.65}
    damper:
      settings:
        - {form: linear, c_ns_per_m: 1500}
        - {form: linear, c_ns_per_m: 4500}
