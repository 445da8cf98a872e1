# kind: error
# expect: past the limit of 1.000e8: a smaller search, or raise limits.evaluations if a study this large is meant
name: m
vehicle_model:
  kind: half_car
  search:
    methods: [nsga2]
    seeds: {count: 1000}
    population: 1000
    generations: 10000
