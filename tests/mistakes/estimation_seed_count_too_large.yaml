# kind: error
# expect: 9000000000000 estimation runs (estimators × sensors × loops × speeds × masses × courses × seeds): the limit is 20000
name: m
estimation:
  seeds: {count: 1000000000000}
  estimators:
    - {name: thesis, kind: count_rule}
