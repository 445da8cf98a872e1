# kind: error
# expect: in `selection.rules[0]`: unknown field `near`
name: m
selection:
  rules:
    - {near: 0.333}

