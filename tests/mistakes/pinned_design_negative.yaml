# kind: error
# expect: field `selection.designs[0]`: suspension damping cs = -2000 N·s/m is out of range
name: m
selection:
  designs: [[17600, -2000], [22500, 2800], [28400, 3200], [35200, 4500]]
