# kind: error
# expect: controller hysteresis = 10 is out of range
name: m
controller:
  hysteresis: 10

