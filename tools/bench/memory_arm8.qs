# The memory measurement's R^8 problem (tools/bench/vs_ompl.sh): an 8-link planar arm whose goal
# cannot be reached, so that a planner's tree only grows. The first joint (+-170 deg) must pass
# 0 deg to turn from pointing up to pointing down, and a block right of the base stops the first
# link there; everything else is open, so trees in R^8 grow freely above and beside the block.
world plane {
  bounds (-4.5, -4.5) (4.5, 4.5)
  box stop { at (0.6, 0) size (0.8, 0.2) }
}

robot arm8 {
  base fixed { at (0, 0) }
  repeat 8 link l {
    joint revolute (-170 deg, 170 deg)
    body capsule 0.5 radius 0.04
    next 0.5
  }
}

quotients arm8 {
  R4 = keep 4 links
}

problem {
  start (90 deg, 0, 0, 0, 0, 0, 0, 0)
  goal  (-90 deg, 0, 0, 0, 0, 0, 0, 0)
  sequence trivial = arm8
  time 600 s
  seed 1
}
