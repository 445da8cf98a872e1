# kind: error
# expect: unknown field `ks`; this section's fields are `ks_n_per_m`
name: m
design_space:
  ks: [17600, 35200]

