# kind: error
# expect: "course1" repeats sweep.course[0]
name: m
sweep:
  course: [course1, course2, course1]
