# bad: two quotients with the same links
world plane {
  bounds (-2, -2) (2, 2)
  disk post { at (1.5, 1.5) radius 0.1 }
}
robot arm {
  base fixed { at (0, 0) }
  repeat 3 link l {
    joint revolute (-170 deg, 170 deg)
    body capsule 0.4 radius 0.03
    next 0.4
  }
}
quotients arm {
  R1 = keep 1 links
  R2 = keep l1
}
problem {
  start (0, 0, 0)
  goal (90 deg, 0, 0)
  sequence R1 R2 arm
}
