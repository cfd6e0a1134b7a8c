# A free-floating planar snake, SE(2) x R^4 (7 dof): the paper's section 5.1 "Free-Floating
# Planar" robot (figures 5 and 6). Its head is a capsule (length 0.5, radius 0.1) free in the
# plane; four links (capsules 0.3 long, radius 0.08) hang behind it on revolute joints (+-90 deg).
#
# The scene: two walls cross the room, each with one door (half width `door`, the snake's half
# width is 0.1), the doors at opposite ends of the walls, with two posts between the walls, so
# the snake has to wind through an S: through the first door near the top, down across the
# middle room, through the second door near the bottom. What makes it hard: the snake is 1.75
# long and its joints bend at most 90 deg, so turning through the S and lining up with each
# door (a slab in heading and joints while the body is in it) takes coordinated motion of all
# seven coordinates. (Calibration: with doors of half width 0.16 to 0.28 no sequence solved
# within 10-20 s; the paper's RRT took 1.5 s on its scene, and the paper found the trivial
# sequence best here.)
#
# Projections (figure 5): R2 (the head's position, a disk of radius 0.1 inside the head),
# SE2 (the head alone), SE2R1, SE2R2, SE2R3 (the head and its first links): 2^5 = 32 sequences.
let door = 0.45     # half width of each door
let wall_t = 0.2    # wall thickness: the length of each door

world plane {
  bounds (-4, -3) (4, 3)
  # wall A at x = -1, door at y = 1.8
  box a_lo { at (-1, (-3 + 1.8 - door) / 2) size (wall_t, 3 + 1.8 - door) }
  box a_hi { at (-1, (3 + 1.8 + door) / 2) size (wall_t, 3 - 1.8 - door) }
  # wall B at x = 1, door at y = -1.8
  box b_lo { at (1, (-3 - 1.8 - door) / 2) size (wall_t, 3 - 1.8 - door) }
  box b_hi { at (1, (3 - 1.8 + door) / 2) size (wall_t, 3 + 1.8 - door) }
  # clutter in the middle room
  disk m1 { at (0, 0.9) radius 0.3 }
  disk m2 { at (0, -0.9) radius 0.3 }
}

robot snake {
  base planar {
    body capsule from (-0.25, 0) to (0.25, 0) radius 0.1
    next 0.35
  }
  repeat 4 link l {
    joint revolute (-90 deg, 90 deg)
    body capsule 0.3 radius 0.08
    next 0.35
  }
}

quotients snake {
  R2    = position disk 0.1
  SE2   = keep 0 links
  SE2R1 = keep 1 links
  SE2R2 = keep 2 links
  SE2R3 = keep 3 links
}

problem {
  start (-3, -1.8, 0, 0, 0, 0, 0)
  goal  ( 2.2,  1.8, 0, 0, 0, 0, 0)
  sequence QRRT_2_7 = R2 snake      # the best measured median (EXPERIMENTS.md, Scene calibration)
  sequence trivial = snake          # plain RRT
  sequence QRRT_3_7 = SE2 snake
  sequence QRRT_2_3_7 = R2 SE2 snake
  sequence QRRT_3_5_7 = SE2 SE2R2 snake
  time 60 s
  seed 1
}
