# Past the thesis: its "statistical deadband" future work as a 10 %
# hysteresis on the controller thresholds (a boundary not yet crossed must
# be exceeded by 10 %, a crossed one undercut by 10 %), to stop the
# flip-flopping between neighbouring states on course 3.
name: thesis_hysteresis
description: Thesis reproduction with 10 % hysteresis on the controller thresholds.
ga:
  population: 100
  generations: 100
  seed: 1
grid:
  n: 200
controller:
  hysteresis: 0.1
sweep:
  mass_kg: [454.5, 504.5, 554.5]
  course: [course1, course2, course3]
  seed: {count: 20}
