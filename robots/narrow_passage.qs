# The narrow passage of the paper's section 5.2 (its last two figures): a 4-dof planar robot, SE(2) x R^1,
# a disk of radius 0.1 carrying one link, has to pass a wall through an opening of width 2 alpha.
# The disk fits whenever alpha >= 0.1. What makes it hard: in the full space the opening is a
# thin slab (x, y, theta and the joint must all line up while the disk is inside the wall), so
# plain RRT needs many samples there; the R2 quotient finds the opening in two dimensions first
# and then only samples fibers over its tree. Sweep alpha with `--set alpha=...`; the paper's
# values 0.34 ... 0.25 and 0.125 ... 0.115 all compile and are solvable (the disk fits for
# alpha >= 0.1). Start and goal sit high on either side of the wall (y = 2, the opening at
# y = 0), so they never see each other through the opening, and the goal faces the other way.
# The paper's claim at alpha = 0.115 (QRRT_24 about an order of magnitude faster than QRRT_4) is
# not reproduced here: sweeping the wall's thickness (0.1 ... 1.6) and the link's length (`arm`,
# 0.4 ... 1.2) gave speed-ups (QRRT_4 mean time / QRRT_24 mean time) between 0.2 and 3.9, and
# plain RRT solved every run within about 12 s (EXPERIMENTS.md, Scene calibration).
let alpha = 0.115
let arm = 0.4           # the link's capsule length (radius 0.04)
let wall = 0.6          # the wall's thickness: a longer passage is a narrower one in C-space

world plane {
  bounds (-3, -3) (3, 3)
  box upper { at (0,  (3 + alpha) / 2) size (wall, 3 - alpha) }
  box lower { at (0, -(3 + alpha) / 2) size (wall, 3 - alpha) }
}

robot disk_link {
  base planar {
    body disk 0.1
    next 0.1
  }
  link l1 {
    joint revolute (-90 deg, 90 deg)
    body capsule arm radius 0.04
  }
}

quotients disk_link {
  R2  = position disk 0.1
  SE2 = keep 0 links
}

problem {
  start (-2,  2, 0, 0)
  goal  ( 2,  2, 180 deg, 0)
  sequence QRRT_4   = disk_link
  sequence QRRT_24  = R2 disk_link
  sequence QRRT_34  = SE2 disk_link
  sequence QRRT_234 = R2 SE2 disk_link
  time 60 s
  seed 1
}
