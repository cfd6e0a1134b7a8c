# A planar 3-link arm on a fixed base; its quotients keep 1 and 2 links.
let post_r = 0.1
world plane {
  bounds (-2, -2) (2, 2)
  for i in 0 .. 4 {
    disk post { at (i - 1.5, 1.5) radius post_r }
  }
  capsule rail { from (-1, -1.5) to (1, -1.5) radius 0.05 }
  box tilted { at (1.5, 0) size (0.2, 0.4) rot 30 deg }
}

robot arm3 {
  base fixed { at (0, 0) body disk 0.05 }
  repeat 3 link l {
    joint revolute (-170 deg, 170 deg)
    body capsule 0.4 radius 0.03
    next 0.4
  }
}

quotients arm3 {
  R1 = keep 1 links
  R2 = keep l1 l2
}

problem {
  start (0, 0, 0)
  goal (90 deg, 0, 0)
  sequence R1 R2 arm3
  time 500 ms
  iterations 10000
  seed 7
  simplify off
}
