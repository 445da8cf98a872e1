# kind: error
# expect: the tyre's contact patch must be a length > 0
name: m
targets: [controllers]
courses:
  pothole:
    - {event: pothole, depth_m: 0.05, length_m: 0.6, edge: sharp, speed_kmh: 50, lead_in_s: 0.5, duration_s: 3}
sweep:
  course: [pothole]
  seed: [0]
controllers:
  baseline: passive
  laws:
    - {name: passive, law: passive, cs_ns_per_m: 3000}
  corner:
    tyre: unilateral
    enveloping: {contact: moving_average, length_m: 0}
