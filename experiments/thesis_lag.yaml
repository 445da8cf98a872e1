# Past the thesis: the pneumatic spring is slow. The same controller and
# designs as thesis.yaml, with a first-order lag of 2 s on every stiffness
# change (damping still switches at once), to see what the instantaneous
# switch of the thesis overstates.
name: thesis_lag
description: Thesis reproduction with a 2 s first-order lag on the spring's stiffness changes.
ga:
  population: 100
  generations: 100
  seed: 1
grid:
  n: 200
controller:
  stiffness_lag_s: 2.0
sweep:
  mass_kg: [454.5, 504.5, 554.5]
  course: [course1, course2, course3]
  seed: {count: 20}
