# kind: error
# expect: a lookup-table law needs each axle's designs and thresholds
name: m
targets: [controllers]
vehicle_model:
  kind: full_car
controllers:
  baseline: passive
  laws:
    - {name: passive, law: passive, cs_ns_per_m: 3000}
    - {name: lookup_table, law: lookup_table}
