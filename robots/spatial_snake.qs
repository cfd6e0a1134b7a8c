# A free-floating spatial snake, SE(3) x R^4 (10 dof), through a twisted pipe: the paper's
# section 5.1 "Free-Floating Spatial" robot (figures 10 and 11). Its head is a capsule (0.3 m,
# radius 0.08) free in space; four links (capsules 0.2 m, radius 0.06) follow on revolute joints
# (+-90 deg) about y, z, y, z, so the body can bend both ways.
#
# Scene (scenes/twisted_pipe.qs): a wall splits the world and the only way through is a pipe,
# 2 m long with an inner width of 0.5 m, whose centre line makes one turn of a helix (radius
# 0.2 m) around its axis: no straight tube as thick as the snake (radius 0.06) runs through it, and the sections are short
# axis-aligned boxes, so the tube's cross-section narrows where it winds. What makes it hard:
# in SE(3) x R^4 the pipe is a long, thin, curved tube; the head has to stay aligned with it
# and the whole body has to follow the bend, a thin set in all ten coordinates. R^3 (the head's
# position, a sphere of radius 0.08 inside the head) sees a wide tube; SE(3) (the head alone)
# a narrower one. (Calibration: with the pipe 3 m long, or 0.3 m wide, or its helix of radius
# 0.3 m, not even the SE(3) tree got through within 20 s.)
#
# Projections (figure 10): R3, SE3 (the head alone), SE3R2 (the head and two links): 2^3 = 8
# sequences.
include "scenes/twisted_pipe.qs"

robot snake3 {
  base spatial {
    body capsule from (-0.15, 0, 0) to (0.15, 0, 0) radius 0.08
    next 0.25
  }
  link l1 {
    joint revolute y (-90 deg, 90 deg)
    body capsule 0.2 radius 0.06
    next 0.25
  }
  link l2 {
    joint revolute z (-90 deg, 90 deg)
    body capsule 0.2 radius 0.06
    next 0.25
  }
  link l3 {
    joint revolute y (-90 deg, 90 deg)
    body capsule 0.2 radius 0.06
    next 0.25
  }
  link l4 {
    joint revolute z (-90 deg, 90 deg)
    body capsule 0.2 radius 0.06
  }
}

quotients snake3 {
  R3    = position sphere 0.08
  SE3   = keep 0 links
  SE3R2 = keep 2 links
}

problem {
  start (-2.4, 0, 0, 0, 0, 0, 0, 0, 0, 0)
  goal  ( 1.2, 0.6, 0.6, 0, 0, 0, 0, 0, 0, 0)
  # Uncalibrated: no sequence solved within 30 s yet (EXPERIMENTS.md, Scene calibration); the
  # first is the one that got furthest (its R3 and SE3 trees through the pipe).
  sequence QRRT_3_6_8_10 = R3 SE3 SE3R2 snake3
  sequence trivial = snake3             # plain RRT
  sequence QRRT_3_10 = R3 snake3
  sequence QRRT_3_6_10 = R3 SE3 snake3
  time 300 s
  seed 1
}
