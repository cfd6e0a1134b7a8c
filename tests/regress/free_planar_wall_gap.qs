# Issue 15, defect 3, as a new user wrote it: a free planar robot (a capsule base of radius 0.1,
# two links of 0.3 with radius 0.05 on +-90 deg joints) through an opening |y| < 0.125 in a wall
# 0.3 thick. With seed 2 the returned path had its base about 1 mm inside the wall over a stretch
# of one segment shorter than the fine step: the fine check stepped in the metric, in which a
# small turn of the base swings the links far. The fine check now also bounds how far any body
# point moves between checked states; `qsplan verify --resolution 1e-6` must pass.
world plane {
  bounds (-2, -1.5) (2, 1.5)
  box upper { at (0, 0.8125) size (0.3, 1.375) }
  box lower { at (0, -0.8125) size (0.3, 1.375) }
}

robot r {
  base planar {
    body capsule from (-0.1, 0) to (0.1, 0) radius 0.1
    next 0.1
  }
  link l1 { joint revolute (-90 deg, 90 deg) body capsule 0.3 radius 0.05 next 0.3 }
  link l2 { joint revolute (-90 deg, 90 deg) body capsule 0.3 radius 0.05 }
}

quotients r {
  R2 = position disk 0.1
  SE2 = keep 0 links
}

problem {
  start (-0.5557, -1.1863, 2.3171, 0.7215, 0.9274)
  goal  (1.5188, 0.7692, 0.1121, 0.1841, -0.2217)
  sequence q = R2 SE2 r
  time 20 s
}
