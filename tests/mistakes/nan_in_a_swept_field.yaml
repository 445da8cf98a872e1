# kind: error
# expect: NaN is not a finite number: give a number, or null where the field may be absent
name: m
sweep:
  fields:
    controller.stiffness_lag_s: [2, .nan]
