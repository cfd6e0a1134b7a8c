world plane { bounds (-5, -5) (5, 5) }
robot arm {
  base fixed { at (0, 0) }
  repeat 4 link l { joint revolute (-170 deg, 170 deg) body capsule 0.5 radius 0.04 next 0.5 }
}
quotients arm {
  R_2 = keep 2 links
  for k in 1 .. 4 { R = keep k links }
}
problem {
  start (0, 0, 0, 0)
  goal (1, 0, 0, 0)
}
