robot arm {
  base fixed { at (0, 0) }
  repeat 8 link l {
    joint revolute (-170 deg, 170 deg)
    body capsule 0.5 radius 0.04
    next 0.5
  }
}
