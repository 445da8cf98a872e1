# kind: error
# expect: transition duration transition_duration_s = 1000000000 s is out of range: it must be a finite number in [0.001, 3600]
name: m
pneumatic:
  transition_duration_s: 1.0e9
