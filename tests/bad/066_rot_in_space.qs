# bad: rot in space
world space {
  bounds (-2, -2, -1) (2, 2, 1)
  box slab { at (0, 0, 0) size (0.2, 1, 1) rot 30 deg }
}
robot drone {
  base spatial {
    body sphere 0.15
  }
  link prop {
    joint continuous z
    body capsule from (-0.2, 0, 0.05) to (0.2, 0, 0.05) radius 0.01
  }
}
quotients drone {
  R3 = position sphere 0.1
  SE3 = keep 0 links
}
problem {
  start (-1.5, 0, 0, 0, 0, 0, 0)
  goal (1.5, 0, 0, 0, 0, 0, 0)
  sequence R3 SE3 drone
}
