# bad: sequence auto given twice
world plane {
  bounds (-3, -3) (3, 3)
  box wall { at (0, 0) size (0.2, 1) }
}
robot snake {
  base planar {
    body disk 0.1
    next 0.1
  }
  link l1 {
    joint revolute (-90 deg, 90 deg)
    body capsule 0.4 radius 0.04
  }
}
quotients snake {
  R2 = position disk 0.1
  SE2 = keep 0 links
}
problem {
  start (-2, 0, 0, 0)
  goal (2, 0, 0, 0)
  sequence auto
  sequence auto
}
