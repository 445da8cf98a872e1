# Golden: robust designs against the nominal ones
# (experiments/robust_design.yaml at smoke size).
name: g_robust
ga:
  population: 24
  generations: 12
  hv_samples: 20000
grid:
  n: 25
objectives:
  nodes: 1000
courses:
  short:
    - {s0: 4.0e-6, speed_kmh: 100, duration_s: 10}
    - {s0: 256.0e-6, speed_kmh: 100, duration_s: 10}
sweep:
  mass_kg: [504.5]
  course: [short]
  seed: [0, 1]
outputs:
  rrd_seeds: []
targets: [robust_evaluate, thresholds]
robust:
  mass_kg: 504.5
  stochastic:
    ms: {relative_normal: {sd: 0.08}}
    kt: {relative_uniform: {half_width: 0.1}}
    cs: {relative_uniform: {half_width: 0.15}}
    ks: {relative_normal: {sd: 0.05}}
  statistic: {mean_plus_k_sigma: {k: 1.645}}
  samples: 4
  seed: 0
  population: 200
