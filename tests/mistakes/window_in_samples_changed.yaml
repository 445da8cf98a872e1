# kind: error
# expect: window = 200 samples disagrees with window_s = 5 s
name: m
controller:
  window: 200
  window_s: 5

