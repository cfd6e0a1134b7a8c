# bad: the problem comes from an included file and its goal is inside a box; the diagnostic
# names the included file's line
world plane {
  bounds (-3, -3) (3, 3)
  box wall { at (1, 1) size (0.5, 0.5) }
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
include "172_goal_hit_in_include.part"
