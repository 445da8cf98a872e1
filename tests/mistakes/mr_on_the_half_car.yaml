# kind: error
# expect: the MR damper runs on the quarter car only
name: m
targets: [controllers]
vehicle_model: {kind: half_car}
controllers:
  baseline: passive
  laws:
    - {name: passive, law: passive, cs_ns_per_m: 3000}
  corner:
    mr: {force_scale: 0.65}
