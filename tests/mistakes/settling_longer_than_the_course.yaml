# kind: error
# expect: course "course1" lasts 200 s, so no sample would be left to measure
name: m
sweep:
  course: [course1]
controllers:
  laws:
    - {name: passive, law: passive, cs_ns_per_m: 3000}
  metrics: {settle_s: 300}
