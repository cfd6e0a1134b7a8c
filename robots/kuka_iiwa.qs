# A fixed-base spatial 7-dof arm with the dimensions of the KUKA LBR iiwa 14 R820, R^7: the
# paper's section 5.1 "Fixed-Base Spatial" robot (figures 7 and 8). Joint axes z y z y z y z
# (A4 turns about y here; the real A4 turns the other way, which only mirrors the limits).
# Distances: 0.36 m base to shoulder (A2), 0.42 m shoulder to elbow (A4), 0.40 m elbow to wrist
# (A6), 0.126 m wrist to flange. Limits +-170, 120, 170, 120, 170, 120, 175 deg. Links are
# capsules of radius 0.09 ... 0.06 m; a two-finger gripper (a 0.05 x 0.2 x 0.08 m box, not part
# of the KUKA) sits on the flange so that A7 matters.
#
# Bodies: each projection R^k keeps the bodies of links 1..k. Link 2 carries the upper arm's
# first half, link 3 its second half, link 4 the forearm's first half, link 5 a short piece of its second half (so that it cannot
# touch link 7's body at the wrist);
# link 6 carries no body, so R^6 would be R^5 with one more joint and the same volume (the
# paper's figure 7 caption), which is why only R1 ... R5 are declared (2^5 = 32 sequences).
#
# Scene (scenes/shelves.qs): the arm starts stretched into the middle compartment of the shelf
# in front of it and must end stretched into the middle compartment of the shelf on its right,
# around the pillar between the shelves. What makes it hard: pulling the arm out of a
# compartment 0.7 m high (the wrist and gripper 0.2 m deep inside it) needs the shoulder, elbow
# and wrist to move together (a thin slab of R^7), and the way in at the goal is the same kind
# of slab. (Calibration: with compartments 0.55 m high and 0.3 to 0.4 m deep RRT solved 1 of 3
# seeds within 20 s and QRRT with R4 or R2 R4 none; the paper's runs took 180 to 300 s.)
include "scenes/shelves.qs"

robot iiwa {
  base fixed {
    body box size (0.3, 0.3, 0.1) at (0, 0, 0.06)
  }
  link a1 {
    joint revolute z (-170 deg, 170 deg)
    body capsule from (0, 0, 0.16) to (0, 0, 0.36) radius 0.09
    next (0, 0, 0.36)
  }
  link a2 {
    joint revolute y (-120 deg, 120 deg)
    body capsule from (0, 0, 0) to (0, 0, 0.21) radius 0.08
    next (0, 0, 0.21)
  }
  link a3 {
    joint revolute z (-170 deg, 170 deg)
    body capsule from (0, 0, 0) to (0, 0, 0.21) radius 0.08
    next (0, 0, 0.21)
  }
  link a4 {
    joint revolute y (-120 deg, 120 deg)
    body capsule from (0, 0, 0) to (0, 0, 0.2) radius 0.07
    next (0, 0, 0.2)
  }
  link a5 {
    joint revolute z (-170 deg, 170 deg)
    # stops 0.14 m short of the wrist: a body up to the wrist would touch link 7's (non-adjacent)
    body capsule from (0, 0, 0) to (0, 0, 0.06) radius 0.07
    next (0, 0, 0.2)
  }
  link a6 {
    joint revolute y (-120 deg, 120 deg)
    next (0, 0, 0)
  }
  link a7 {
    joint revolute z (-175 deg, 175 deg)
    body capsule from (0, 0, 0) to (0, 0, 0.126) radius 0.06
    body box size (0.05, 0.2, 0.08) at (0, 0, 0.166)
  }
}

quotients iiwa {
  R1 = keep 1 links
  R2 = keep 2 links
  R3 = keep 3 links
  R4 = keep 4 links
  R5 = keep 5 links
}

problem {
  start (0, 90 deg, 0, 0, 0, 0, 0)
  goal  (-90 deg, 90 deg, 0, 0, 0, 0, 0)
  # The best measured over all 32 sequences (EXPERIMENTS.md, 5.1 KUKA): the arm without its
  # wrist (R4, R5) decides; 19 of 20 seeds within 20 s, median 0.033 s, plain RRT 14 of 20.
  sequence QRRT_3_4_5_7 = R3 R4 R5 iiwa
  sequence QRRT_1_3_5_7 = R1 R3 R5 iiwa   # the best of the first calibration's five (5 seeds)
  sequence trivial = iiwa                 # plain RRT
  sequence QRRT_5_7 = R5 iiwa
  sequence QRRT_4_7 = R4 iiwa
  sequence QRRT_2_4_7 = R2 R4 iiwa
  time 300 s
  seed 1
}
