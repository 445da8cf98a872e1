# kind: error
# expect: NaN is not a finite number: a swept value must be finite
name: m
sweep:
  fields:
    controller.stiffness_lag_s: [2, .nan]
