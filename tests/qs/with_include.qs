# A fixed 2-link arm in a world that comes from an included file.
let post_r = 0.1
include "scene_posts.qs"

robot arm {
  base fixed { at (0, 0) }
  repeat 2 link l {
    joint revolute (-170 deg, 170 deg)
    body capsule 0.5 radius 0.04
    next 0.5
  }
}

problem {
  start (0, 0)
  goal (90 deg, 0)
}
