# kind: error
# expect: the laws run on the half_car at its own mass
name: m
targets: [controllers]
vehicle_model:
  kind: half_car
controllers:
  baseline: passive
  mass_kg: [504.5]
  laws:
    - {name: passive, law: passive, cs_ns_per_m: 3000}
    - {name: sh_add, law: sh_add, crossover_hz: 1.5}
