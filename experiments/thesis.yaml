# The thesis reproduction (chapters 3 and 4): three sprung masses, the three
# road courses of Tables 4-1..4-3 (100 s per segment), 20 road seeds per
# course, NSGA-II at pymoo's defaults, a 200 x 200 reference grid, the
# selection rules of Table 3-2 and the lookup-table controller of Appendix C
# with thresholds derived from the model. Every setting not written here is
# the default, which is the thesis' own (see `susplab plan` for the DAG).
name: thesis
description: Reproduction of the thesis' Tables 3-1..3-8 and 4-4..4-30 with Monte Carlo intervals.
ga:
  population: 100
  generations: 100
  seed: 1
grid:
  n: 200
thresholds:
  source: model
  placement: class_bound
sweep:
  mass_kg: [454.5, 504.5, 554.5]
  course: [course1, course2, course3]
  seed: {count: 20}
outputs:
  rrd_seeds: [0]
