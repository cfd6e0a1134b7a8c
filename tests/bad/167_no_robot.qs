# bad: a world without a robot
world plane {
  bounds (-3, -3) (3, 3)
}
problem {
  start (0, 0, 0)
  goal (1, 0, 0)
}
