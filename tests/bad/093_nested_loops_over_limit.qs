# bad: nested loops of 1000 x 1001 obstacles
world plane {
  bounds (-3, -3) (3, 3)
  for i in 0 .. 1000 {
    for j in 0 .. 1001 {
      disk post { at (i / 1000, j / 1000) radius 0.0001 }
    }
  }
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
  sequence R2 SE2 snake
}
