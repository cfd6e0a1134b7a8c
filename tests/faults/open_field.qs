# A problem every planner solves in a few iterations: for the output-file tests, which need a
# solved plan to write.
world plane {
  bounds (-3, -3) (3, 3)
  disk post { at (0, 2) radius 0.3 }
}

robot puck {
  base planar {
    body disk 0.1
    next 0.1
  }
  link arm {
    joint revolute (-90 deg, 90 deg)
    body capsule 0.2 radius 0.03
  }
}

problem {
  start (-2, 0, 0, 0)
  goal (2, 0, 0, 0)
  time 10 s
  seed 1
}
