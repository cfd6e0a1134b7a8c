let n = 100
world plane { bounds (-5, -5) (5, 5) }
robot arm {
  base fixed { at (0, 0) }
  repeat n link l { joint revolute (-170 deg, 170 deg) body capsule 0.04 radius 0.01 next 0.04 }
}
quotients arm {
  for k in 1 .. n { R = keep k links }
}
problem {
  start (0 deg, 0, 0, 0, 0)
  goal (1 deg, 0, 0, 0, 0)
}
