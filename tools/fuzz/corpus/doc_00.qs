# A planar arm of four links on a fixed base, reaching over a wall.
let len = 0.5

world plane {
  bounds (-3, -3) (3, 3)
  box wall { at (1.2, 0.8) size (0.2, 1.2) }
  disk post { at (-1, 1) radius 0.2 }
}

robot arm {
  base fixed { at (0, 0) body disk 0.1 }
  repeat 4 link l {
    joint revolute (-170 deg, 170 deg)
    body capsule len radius 0.04
    next len
  }
}

quotients arm {
  R1 = keep 1 links
  R2 = keep l1 l2
}

problem {
  start (0, 0, 0, 0)
  goal  (90 deg, 0, 0, 0)
  sequence R1 R2 arm          # named QRRT_(1,2,4) after its dimensions
  sequence direct = arm       # plain RRT
}
