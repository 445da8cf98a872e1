# kind: error
# expect: 0.5 is outside the physical range 1 .. 500 of a speed in km/h
name: m
courses:
  slow:
    - {s0: 4.0e-6, speed_kmh: 0.5, duration_s: 30}
sweep:
  course: [slow]
