# A fixed-base planar arm with 8 revolute links (+-170 deg), configuration space R^8: the 8-dof
# version of the paper's section 5.1 "Fixed-Base Planar" manipulator (figures 3 and 4). All
# versions share scenes/planar_arm_scene.qs and the same total reach 4: the link length is
# 4 / 8 = 0.5, so only the number of joints changes between planar_arm_5/6/7/8.qs.
#
# What makes it hard: the first links stand in a narrow well (half width 0.25, 1.4 high), so
# in R^8 every configuration that gets out of the well is a thin slab in the first joints;
# the outer links, swinging from the right to the left between the well's top and a block
# over it, must fold while the inner ones stay upright. Plain RRT samples all 8 joints
# uniformly and rarely lands in that slab. A quotient R^k with the links that reach the well's
# top finds the upright well configurations in a low-dimensional space, and the next level
# samples only over its tree.
#
# Projections: R1 ... R7 remove end links (efficient ALDS), 2^7 = 128 sequences.
include "scenes/planar_arm_scene.qs"

let len = 4 / 8

robot arm8 {
  base fixed { at (0, 0) }
  repeat 8 link l {
    joint revolute (-170 deg, 170 deg)
    body capsule len radius 0.04
    next len
  }
}

quotients arm8 {
  R1 = keep 1 links
  R2 = keep 2 links
  R3 = keep 3 links
  R4 = keep 4 links
  R5 = keep 5 links
  R6 = keep 6 links
  R7 = keep 7 links
}

problem {
  start (90 deg, 0, 0, -90 deg, 0, 0, 0, 0)
  goal  (90 deg, 0, 0, 90 deg, 0, 0, 0, 0)
  sequence odd = R1 R3 R5 R7 arm8     # the best measured (EXPERIMENTS.md, Scene calibration)
  sequence even = R2 R4 R6 arm8
  sequence well = R3 arm8             # the links that stand in the well
  sequence q4 = R4 arm8
  sequence trivial = arm8             # plain RRT
  time 60 s
  seed 1
}
