# kind: error
# expect: unknown field `size`; this section's fields are `n`
name: m
grid:
  size: 100

