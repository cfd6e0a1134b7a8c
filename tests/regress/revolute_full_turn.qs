# Issue 15, defect 2, as a new user wrote it: a planar arm of 7 links whose first joint is
# `revolute (-3.141593 rad, 3.141593 rad)`. It was planned as if continuous, so most paths from
# 170 deg to -170 deg turned joint 1 the short way through its stop at +-180 deg. A revolute joint
# never wraps: the path must turn it the long way, through 0 (and `qsplan check` warns that one
# whole turn between stops may have been meant as `joint continuous`). The post stands in the
# stretched arm's way at 0 deg, so the arm must fold to pass it; nothing is in its way at 180.
world plane {
  bounds (-4, -4) (4, 4)
  disk post { at (2, 0) radius 0.2 }
}

robot arm {
  base fixed { at (0, 0) body disk 0.05 }
  link l1 {
    joint revolute (-3.141593 rad, 3.141593 rad)
    body capsule 0.4 radius 0.03
    next 0.4
  }
  repeat 6 link k {
    joint revolute (-90 deg, 90 deg)
    body capsule 0.4 radius 0.03
    next 0.4
  }
}

problem {
  start (170 deg, 0, 0, 0, 0, 0, 0)
  goal  (-170 deg, 0, 0, 0, 0, 0, 0)
  sequence direct = arm
  iterations 20000
}
