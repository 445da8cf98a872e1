# kind: error
# expect: field `thresholds.speed_kmh`: threshold speed speed_kmh = -5 km/h
name: m
objectives:
  speed_kmh: 100
thresholds:
  speed_kmh: -5

