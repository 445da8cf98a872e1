# kind: error
# expect: `given` needs thresholds.values
name: m
thresholds:
  source: given

