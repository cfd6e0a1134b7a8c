world plane { bounds (-5, -5) (5, 5) }
robot arm {
  base fixed { at (0, 0) }
  repeat 3 link l { joint revolute (-170 deg, 170 deg) body capsule 0.5 radius 0.04 next 0.5 }
}
problem {
  start (0, 0, 0) rest 0
  goal (1, 0, 0)
}
