# The start is enclosed: a closed square of walls around it. Every level's tree can only fill the
# square; the plan must end at its time limit with exit 1, not hang.
world plane {
  bounds (-3, -3) (3, 3)
  box north { at (-2, 0.5) size (1.2, 0.2) }
  box south { at (-2, -0.5) size (1.2, 0.2) }
  box west { at (-2.5, 0) size (0.2, 1.2) }
  box east { at (-1.5, 0) size (0.2, 1.2) }
}

robot puck {
  base planar {
    body disk 0.1
    next 0.1
  }
  link arm {
    joint revolute (-90 deg, 90 deg)
    body capsule 0.2 radius 0.03
  }
}

quotients puck {
  R2 = position disk 0.1
  SE2 = keep 0 links
}

problem {
  start (-2, 0, 0, 0)
  goal (2, 0, 0, 0)
  sequence R2 SE2 puck
  time 2 s
  seed 1
}
