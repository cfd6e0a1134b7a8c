# golden: robot no dof
world plane {
  bounds (-3, -3) (3, 3)
  box wall { at (0, 0) size (0.2, 1) }
}
robot post {
  base fixed { body disk 0.2 }
}
problem {
  start (0)
  goal (0)
}
