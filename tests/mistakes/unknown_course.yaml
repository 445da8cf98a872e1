# kind: error
# expect: unknown course "course4"
name: m
sweep:
  course: [course4]

