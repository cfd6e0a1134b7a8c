# The bench tests' problem: a planar 3-link arm that has to swing past a post, small enough that a
# run takes milliseconds. Runs are limited by iterations, not time, so they are deterministic:
# the same seed gives the same iterations, outcome and path, whatever the machine's load.
let post_r = 0.15
let post_y = 0.9

world plane {
  bounds (-2, -2) (2, 2)
  disk post { at (0.6, post_y) radius post_r }
  box wall { at (-1.2, 0.8) size (0.2, 0.9) }
}

robot arm {
  base fixed { at (0, 0) body disk 0.05 }
  repeat 3 link l {
    joint revolute (-170 deg, 170 deg)
    body capsule 0.4 radius 0.03
    next 0.4
  }
}

quotients arm {
  R1 = keep 1 links
  R2 = keep 2 links
}

problem {
  start (0, 0, 0)
  goal (150 deg, 0, 0)
  sequence best = R1 R2 arm
  sequence plain = arm
  time 1000 s
  iterations 300
  seed 1
}
