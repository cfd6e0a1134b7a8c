# golden: quotient keeps all
world plane {
  bounds (-3, -3) (3, 3)
  box wall { at (0, 0) size (0.2, 1) }
}
robot arm {
  base fixed { at (0, 0) }
  repeat 8 link l {
    joint revolute (-170 deg, 170 deg)
    body capsule 0.3 radius 0.04
    next 0.3
  }
}
quotients arm {
  R8 = keep 8 links
}
problem {
  start (0, 0, 0, 0, 0, 0, 0, 0)
  goal (1, 0, 0, 0, 0, 0, 0, 0)
}
