# kind: warning
# expect: the tire (30000 N/m) is softer than the stiffest spring
name: m
vehicle:
  tire_stiffness_n_per_m: 30000
