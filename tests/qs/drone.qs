# A spatial base (SE(3)) with a sphere body and one continuous joint, from a rotated start (roll,
# pitch and yaw) to the unrotated goal, through the window that the slab leaves at y > 0.8 (the
# slab spans the whole height, so the drone has to go round it in y).
world space {
  bounds (-2, -2, -1) (2, 2, 1)
  box slab { at (0, -0.6, 0) size (0.2, 2.8, 2) rpy (0, 0, 10 deg) }
  sphere ball { at (1, 1, 0) radius 0.3 }
  capsule pole { from (-1, -1, -1) to (-1, -1, 1) radius 0.05 }
}

robot drone {
  base spatial {
    bounds (-2, -2, -1) (2, 2, 1)
    body sphere 0.15
    body box size (0.5, 0.1, 0.05)
  }
  link prop {
    joint continuous z
    body capsule from (-0.2, 0, 0.05) to (0.2, 0, 0.05) radius 0.01
  }
}

quotients drone {
  R3 = position sphere 0.1
  SE3 = keep 0 links
}

problem {
  start (-1.5, 0, 0, 10 deg, -30 deg, 90 deg, 0)
  goal (1.5, 0, 0, 0, 0, 0, 0)
  sequence R3 SE3 drone
}
