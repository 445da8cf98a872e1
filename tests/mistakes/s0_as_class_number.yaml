# kind: warning
# expect: s0 = 4 m³ is outside 1e-7 .. 1e-2 m³
name: m
courses:
  c:
    - {s0: 4, speed_kmh: 100}
sweep:
  course: [c]

