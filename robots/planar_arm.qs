# The paper's fixed-base planar manipulator (section 5.1, figures 3 and 4) with n revolute links,
# n a constant: one file for the dof sweep of figure 4,
#   qsplan bench robots/planar_arm.qs --sweep n=5:8:1
# which recompiles the file for each n, so each size gets its own 2^(n-1) sequences.
# planar_arm_5/6/7/8.qs are the same scene and robot with the link count written out (and, for 5
# links, the fold one joint lower); this file folds at joint 4 for every n.
#
# What makes it hard: the first links stand in a narrow well (scenes/planar_arm_scene.qs), so in
# R^n every configuration that gets out of the well is a thin slab in the first joints, and the
# outer links must fold under the block over the well while the inner ones stay upright. A
# quotient R^k with the links that reach the well's top finds the upright configurations in a
# low-dimensional space; the next level samples only over its tree.
include "scenes/planar_arm_scene.qs"

let n = 8            # links; the total reach stays 4
let len = 4 / n

robot arm {
  base fixed { at (0, 0) }
  repeat n link l {
    joint revolute (-170 deg, 170 deg)
    body capsule len radius 0.04
    next len
  }
}

quotients arm {
  for k in 1 .. n { R = keep k links }    # R_1 ... R_(n-1): remove end links (efficient)
}

problem {
  start (90 deg, 0, 0, -90 deg) rest 0
  goal  (90 deg, 0, 0, 90 deg) rest 0
  sequence trivial = arm                  # plain RRT; the bench enumerates all 2^(n-1) sequences
  time 60 s
  seed 1
}
