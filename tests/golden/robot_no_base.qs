# golden: robot no base
world plane {
  bounds (-3, -3) (3, 3)
  box wall { at (0, 0) size (0.2, 1) }
}
robot arm {
  link l1 {
    joint revolute (-1, 1)
  }
}
problem {
  start (0)
  goal (1)
}
