let alpha = 0.115                     # half the opening; try --set alpha=0.2

world plane {
  bounds (-3, -3) (3, 3)
  box upper { at (0,  (3 + alpha) / 2) size (0.6, 3 - alpha) }
  box lower { at (0, -(3 + alpha) / 2) size (0.6, 3 - alpha) }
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
  R2  = position disk 0.1             # fits inside the base's disk: admissible
  SE2 = keep 0 links
}

problem {
  start (-2, 0, 0, 0)
  goal  ( 2, 0, 0, 0)
  sequence R2 SE2 snake               # QRRT_(2,3,4)
}
