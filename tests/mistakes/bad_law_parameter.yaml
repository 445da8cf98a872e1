# kind: error
# expect: law passive takes no c_sky_ns_per_m
name: m
controllers:
  laws:
    - {name: p, law: passive, c_sky_ns_per_m: 2500}

