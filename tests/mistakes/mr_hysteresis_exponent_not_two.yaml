# kind: error
# expect: only n = 2 is taken
name: m
targets: [controllers]
controllers:
  baseline: passive
  laws:
    - {name: passive, law: passive, cs_ns_per_m: 3000}
  corner:
    mr:
      force_scale: 0.65
      parameters:
        c0a_ns_per_m: 2100
        c0b_ns_per_m_v: 350
        k0_n_per_m: 4690
        c1a_ns_per_m: 28300
        c1b_ns_per_m_v: 295
        k1_n_per_m: 500
        x0_m: 0.143
        alpha_a_n_per_m: 14000
        alpha_b_n_per_m_v: 69500
        gamma_per_m2: 3.63e6
        beta_per_m2: 3.63e6
        a: 301
        n: 1.5
        eta_per_s: 190
