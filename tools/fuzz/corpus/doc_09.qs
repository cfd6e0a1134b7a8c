problem {
  robot arm                      # optional when the file has one robot
  start (0, 0, 0, 0, 0, 0, 0, 0)
  goal  (90 deg, 0, 0, 0, 0, 0, 0, 0)
  sequence trivial = arm
  sequence best = R2 R4 arm
  range 0                        # 0: 0.2 x the extent of each level
  goal_bias 0.05
  resolution 0.01                # edge checking step, as a fraction of each level's extent
  time 60 s                      # `s` (the default) or `ms`
  iterations 0                   # 0: no iteration limit
  seed 1
  simplify on                    # shortcut the final path
}
