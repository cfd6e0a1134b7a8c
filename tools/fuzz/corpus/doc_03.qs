world plane {
  bounds (-3, -3) (3, 3)
  box upper { at (0, 1.5) size (0.2, 2.8) }
  box tilted { at (1, -1) size (0.4, 0.1) rot 30 deg }
  disk post { at (-1, 1) radius 0.2 }
  capsule rail { from (-2, -2) to (-1, -2.5) radius 0.05 }
  capsule wire { from (2, -2) to (2, 2) radius 0 }     # radius 0: a plain segment
}
