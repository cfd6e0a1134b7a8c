# bad: the goal inside a sphere obstacle of a space world (the message says `sphere`)
world space {
  bounds (-3, -3, -3) (3, 3, 3)
  sphere ball { at (2, 0, 0) radius 0.5 }
}
robot drone {
  base spatial {
    body sphere 0.1
  }
}
problem {
  start (-2, 0, 0, 0, 0, 0)
  goal (2, 0.2, 0, 0, 0, 0)
}
