# kind: error
# expect: spans 0.04 m of road over 5 samples: distances must be in metres
name: m
courses:
  measured:
    - {event: measured, file: profile_in_km.csv, speed_kmh: 50, lead_in_s: 0.5, duration_s: 5}
sweep:
  course: [measured]
