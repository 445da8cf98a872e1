# kind: error
# expect: past the limit of 3.600e7 s: fewer seeds, courses or laws, or raise limits.simulated_s if a study this large is meant
name: m
courses:
  long:
    - {s0: 4.0e-6, speed_kmh: 100, duration_s: 10000}
sweep:
  course: [long]
  seed: {count: 2000}
