# A fixed-base planar arm with 7 revolute links (+-170 deg), configuration space R^7: the 7-dof
# version of the paper's section 5.1 "Fixed-Base Planar" manipulator (figures 3 and 4). All
# versions share scenes/planar_arm_scene.qs and the same total reach 4: the link length is
# 4 / 7 = 0.5714, so only the number of joints changes between planar_arm_5/6/7/8.qs.
#
# What makes it hard: the first links stand in a narrow well (half width 0.25, 1.4 high), so
# in R^7 every configuration that gets out of the well is a thin slab in the first joints;
# the outer links, swinging from the right to the left between the well's top and a block
# over it, must fold while the inner ones stay upright. Plain RRT samples all 7 joints
# uniformly and rarely lands in that slab. A quotient R^k with the links that reach the well's
# top finds the upright well configurations in a low-dimensional space, and the next level
# samples only over its tree.
#
# Projections: R1 ... R6 remove end links (efficient ALDS), 2^6 = 64 sequences.
include "scenes/planar_arm_scene.qs"

let len = 4 / 7

robot arm7 {
  base fixed { at (0, 0) }
  repeat 7 link l {
    joint revolute (-170 deg, 170 deg)
    body capsule len radius 0.04
    next len
  }
}

quotients arm7 {
  R1 = keep 1 links
  R2 = keep 2 links
  R3 = keep 3 links
  R4 = keep 4 links
  R5 = keep 5 links
  R6 = keep 6 links
}

problem {
  start (90 deg, 0, 0, -90 deg, 0, 0, 0)
  goal  (90 deg, 0, 0, 90 deg, 0, 0, 0)
  sequence even = R2 R4 R6 arm7     # the best measured (EXPERIMENTS.md, Scene calibration)
  sequence q4 = R4 arm7
  sequence trivial = arm7             # plain RRT
  time 60 s
  seed 1
}
