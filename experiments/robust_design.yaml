# Robust designs (past the thesis): the thesis' car at 504.5 kg with four
# uncertain parameters — sprung mass ±8 % (normal sd; the load), tire
# stiffness ±10 % (uniform; pressure and wear), damper tolerance ±15 %
# (uniform), spring rate 5 % (normal sd). The GA (pymoo's defaults,
# 100 × 100) minimises mean + 1.645 sd of each normalised objective over
# 16 perturbed cars per design (common random numbers), normalised by the
# nominal car's extremes over the design box (Table 3-1 at 504.5 kg); the
# selection (Table 3-2 rules) and the thresholds are rebuilt from that
# robust Pareto set; nominal and robust designs are then compared on 1,000
# other perturbed cars: 95th-percentile objectives with distribution-free
# intervals.
#
# Sizes: one grid (200 × 200) and one nominal GA for the extremes and the
# nominal designs; one robust GA (10,000 designs × 16 cars = 160,000
# frequency-domain evaluations); the comparison 8 designs × 1,000 cars.
name: robust_design
description: Robust designs under stochastic sprung mass, tire stiffness, damper tolerance and spring rate against the nominal ones.
ga:
  population: 100
  generations: 100
  seed: 1
grid:
  n: 200
sweep:
  mass_kg: [504.5]
  course: [course1]
  seed: {count: 2}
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
  samples: 16
  seed: 0
  population: 1000
