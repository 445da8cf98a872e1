# The thesis reproduction with Appendix C's published thresholds instead of
# thresholds derived from the model: a faithful replay of the thesis'
# controller. Shares every node upstream of the thresholds with thesis.yaml.
name: thesis_published
description: Thesis reproduction replaying Appendix C's published controller thresholds.
ga:
  population: 100
  generations: 100
  seed: 1
grid:
  n: 200
thresholds:
  source: published
sweep:
  mass_kg: [454.5, 504.5, 554.5]
  course: [course1, course2, course3]
  seed: {count: 20}
