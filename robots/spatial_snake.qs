# A free-floating spatial snake, SE(3) x R^4 (10 dof), through a twisted pipe: the paper's
# section 5.1 "Free-Floating Spatial" robot (figures 9 and 10). Its head is a capsule (0.2 m,
# radius 0.06) free in space; four links (capsules 0.1 m, radius 0.05, joints 0.14 m apart) follow
# on revolute joints (+-90 deg) about y, z, y, z, so the body can bend both ways. The whole snake
# is 0.93 m long; it starts and ends stretched along +x, so it goes through tail first.
#
# Scene (scenes/twisted_pipe.qs): a wall splits a small room (3 x 1.4 x 1.4 m); the only way
# through is a pipe 1 m long, 0.5 m wide inside, whose centre line makes one turn of a helix of
# radius 0.1 m around its axis, out of 24 short square sections (the helix is smaller than the
# head's free half width, 0.19 m, so a straight line still runs through). What makes it hard: in
# SE(3) x R^4 the pipe is a thin curved tube in which the head's heading and all four joints must
# stay near the tube's direction at once; with the default range (0.2 x each level's extent, about
# 2 here for the full robot, whose joints dominate the extent) a plain RRT step from inside the
# pipe towards a uniform sample almost always leaves the tube. SE(3), the head alone, has half that
# range and no joints: its tree threads the pipe, and the full level then samples joints over the
# head poses it found. The trees of every sequence either get through quickly or stall (the
# timings are bimodal); see EXPERIMENTS.md, Scene calibration, for what was tried: a 2 m pipe
# with a 0.2 m helix (the previous calibration) was solved by no sequence within 15-40 s, and an
# explicit small range (`--set step=0.4`) made plain RRT as fast as any QRRT sequence. With
# `--extend partial` (a blocked step keeps its free part; not the paper's algorithm, so not the
# file's default) the full level follows the lower trees into the pipe: `qsplan
# robots/spatial_snake.qs --sequence QRRT_3_6_10 --extend partial` solved 38 of 40 seeds within
# 30 s (median 0.11 s), plain RRT with the same setting 27 (median 3.5 s); EXPERIMENTS.md.
#
# Projections (figure 9): R3 (a sphere of radius 0.06 in the head), SE3 (the head alone), SE3R2
# (the head and two links): 2^3 = 8 sequences.
include "scenes/twisted_pipe.qs"

let head_r = 0.06     # the head's radius (its capsule is 2 x head_half long)
let head_half = 0.1
let link_len = 0.1    # each link's capsule
let link_r = 0.05
let step = 0          # the planner's range; 0: 0.2 x each level's extent
let bend = 90 deg     # every joint turns within +-bend
let gap = 0.04        # from one capsule's end to the next joint
let start_rpy_r = 0   # the head's orientation at the start and at the goal (roll, pitch, yaw)
let start_rpy_p = 0
let start_rpy_y = 0
let goal_rpy_r = 0
let goal_rpy_p = 0
let goal_rpy_y = 0

robot snake3 {
  base spatial {
    body capsule from (-head_half, 0, 0) to (head_half, 0, 0) radius head_r
    next head_half + 0.1
  }
  link l1 {
    joint revolute y (-bend, bend)
    body capsule link_len radius link_r
    next link_len + gap
  }
  link l2 {
    joint revolute z (-bend, bend)
    body capsule link_len radius link_r
    next link_len + gap
  }
  link l3 {
    joint revolute y (-bend, bend)
    body capsule link_len radius link_r
    next link_len + gap
  }
  link l4 {
    joint revolute z (-bend, bend)
    body capsule link_len radius link_r
  }
}

quotients snake3 {
  R3    = position sphere head_r
  SE3   = keep 0 links
  SE3R2 = keep 2 links
}

problem {
  start (-pipe_len / 2 - room_x + 0.1, 0, 0, start_rpy_r, start_rpy_p, start_rpy_y, 0, 0, 0, 0)
  goal  (pipe_len / 2 + head_half + head_r + 0.05, 0.3, 0.3, goal_rpy_r, goal_rpy_p, goal_rpy_y, 0, 0, 0, 0)
  # The best measured (EXPERIMENTS.md, Scene calibration): the head alone first.
  sequence QRRT_6_10 = SE3 snake3
  sequence trivial = snake3             # plain RRT
  sequence QRRT_3_10 = R3 snake3
  sequence QRRT_3_6_10 = R3 SE3 snake3
  sequence QRRT_3_6_8_10 = R3 SE3 SE3R2 snake3
  range step
  time 300 s
  seed 1
}
