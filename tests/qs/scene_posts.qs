# A scene to include: the world, with a row of posts sized by `post_r` from the including file.
world plane {
  bounds (-2, -2) (2, 2)
  for i in 0 .. 4 {
    disk post { at (i - 1.5, 1.5) radius post_r }
  }
  capsule rail { from (-1, -1.5) to (1, -1.5) radius 0.05 }
}
