# golden: quotient only fixed links removed
world plane {
  bounds (-3, -3) (3, 3)
  box wall { at (0, 0) size (0.2, 1) }
}
robot arm {
  base fixed { at (0, 0) }
  link l1 {
    joint revolute (-1, 1)
    body capsule 0.3 radius 0.04
    next 0.3
  }
  link l2 {
    joint fixed
    body capsule 0.3 radius 0.04
  }
}
quotients arm {
  R1 = keep 1 links
}
problem {
  start (0)
  goal (1)
}
