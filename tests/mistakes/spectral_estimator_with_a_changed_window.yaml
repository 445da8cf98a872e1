# kind: error
# expect: decides over its own fixed window and decision period
name: m
controller:
  window_s: 5.0
estimation:
  estimators:
    - {name: counts, kind: count_rule}
    - {name: rms, kind: rms_corrected}
