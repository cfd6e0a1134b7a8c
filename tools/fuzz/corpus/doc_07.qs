quotients snake {
  R2  = position disk 0.1      # only (x, y); the body is a disk at the base origin
  SE2 = keep 0 links            # the base with its own bodies
  SE2R1 = keep 1 links
}
