# kind: error
# expect: longer than the step segment it envelops
name: m
targets: [controllers]
courses:
  kerb:
    - {event: step, height_m: 0.1, ramp_m: 0.05, speed_kmh: 10, lead_in_s: 0.5, duration_s: 2}
sweep:
  course: [kerb]
  seed: [0]
controllers:
  baseline: passive
  laws:
    - {name: passive, law: passive, cs_ns_per_m: 3000}
  corner:
    tyre: unilateral
    # 25 m, where 0.25 m was meant
    enveloping: {contact: moving_average, length_m: 25}
