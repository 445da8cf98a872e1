# Does a wider damping range help the switched controller more than a wider
# stiffness range? Three variants of the thesis experiment, run on the same
# road seeds so that every difference is paired seed by seed:
#   thesis_box  the thesis' box, ks 17.6-35.2 kN/m and cs 1500-4500 N·s/m;
#   wide_cs     the damping range widened: its max/min ratio squared about
#               the same geometric centre (3 -> 9: 870-7800 N·s/m);
#   wide_ks     the stiffness range widened the same way (2 -> 4:
#               12.4-49.8 kN/m).
# Each variant runs its own GA, grid and trade-off selection, so the four
# designs move with the box; the controller's thresholds are pinned to the
# values the thesis experiment derives for its own box (thresholds.parquet,
# column `used`, rounded to 1 mm/s²), so the thresholds do not move and the
# question is about the designs alone. Compare the variants with
#   susplab compare range_study/thesis_box range_study/wide_cs
# (`make range-study` prints both comparisons).
name: range_study
description: Wider damping range against wider stiffness range, thresholds pinned, paired roads.
ga:
  population: 100
  generations: 100
  seed: 1
grid:
  n: 200
thresholds:
  source: given
  values:
    - [19.790, 9.895, 4.947]
    - [16.176, 8.088, 4.044]
    - [14.954, 7.477, 3.739]
    - [12.045, 6.023, 3.011]
sweep:
  mass_kg: [454.5, 504.5, 554.5]
  course: [course1, course2, course3]
  seed: {count: 20}
  mode: zip
  names: [thesis_box, wide_cs, wide_ks]
  fields:
    design_space.cs_ns_per_m: [[1500, 4500], [870, 7800], [1500, 4500]]
    design_space.ks_n_per_m: [[17600, 35200], [17600, 35200], [12400, 49800]]
outputs:
  rrd_seeds: [0]
acknowledge:
  - field: design_space.ks_n_per_m
    reason: the wide_ks variant widens the stiffness range on purpose; its softest designs sag more than a real suspension's travel, which bounds what that variant's gains mean
