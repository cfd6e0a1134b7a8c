# bad: a problem block with nothing in it
world plane {
  bounds (-3, -3) (3, 3)
}
robot r {
  base planar { body disk 0.1 }
}
problem {
}
