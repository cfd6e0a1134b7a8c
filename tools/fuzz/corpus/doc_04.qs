world plane {
  bounds (0, 0) (10, 2)
  for i in 0 .. 10 {
    disk post { at (i + 0.5, 1) radius 0.1 }
  }
}
