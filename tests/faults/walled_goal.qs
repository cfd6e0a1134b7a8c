# Unsolvable: the goal is free but inside a closed square of walls, so no path reaches it. A plan
# must stop at its time or iteration limit (exit 1, "not solved: ... limit ... reached").
world plane {
  bounds (-3, -3) (3, 3)
  box north { at (2, 0.6) size (1.4, 0.2) }
  box south { at (2, -0.6) size (1.4, 0.2) }
  box west { at (1.4, 0) size (0.2, 1.4) }
  box east { at (2.6, 0) size (0.2, 1.4) }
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
  sequence plain = puck
  time 60 s
  seed 1
}
