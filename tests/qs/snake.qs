# The paper's narrow-passage robot: a planar base with a disk body and one link, through a gap of
# width alpha (passable when alpha >= 0.1, the disk's radius).
let alpha = 0.115
let gap_half = alpha / 2

world plane {
  bounds (-3, -3) (3, 3)
  box upper { at (0, (3 + gap_half) / 2) size (0.2, 3 - gap_half) }
  box lower { at (0, -(3 + gap_half) / 2) size (0.2, 3 - gap_half) }
}

robot snake {
  base planar {
    body disk 0.1
    next 0.1
  }
  link l1 {
    joint revolute (-90 deg, 90 deg)
    body capsule 0.5 radius 0.05
  }
}

quotients snake {
  R2  = position disk 0.1
  SE2 = keep 0 links
}

problem {
  start (-2, 0, 0, 0)
  goal  (2, 0, 0, 0)
  sequence R2 SE2 snake
  sequence plain = snake
  time 10 s
}
