# bad: the start on a disk obstacle of a plane world (the message says `disk`, not `sphere`)
world plane {
  bounds (-3, -3) (3, 3)
  disk post { at (-2, 0) radius 0.3 }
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
  goal (2, 0, 0, 0)
  start (-2, 0.1, 0, 0)
  sequence R2 SE2 snake
}
