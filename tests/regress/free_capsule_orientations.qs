# Issue 15, defect 1, as a new user wrote it: one capsule free in space, start and goal 1 m apart
# with any orientation. Goals whose quaternion q has q . q an ulp below 1 were never reached
# (acos(q . q) is 1.5e-8, above the 1e-9 goal tolerance); this goal was one of them. The test
# (tests/test_plan_cli.cpp) also draws 20 start/goal pairs with uniform roll, pitch and yaw
# through the `let`s below.
let sx = 0.5
let sy = 0.5
let sz = 0.5
let sr = 0
let sp = 0
let sw = 0
let gx = 1.2
let gy = 1.2
let gz = 1.05
let gr = 0
let gp = 1.5707963057214724
let gw = 0

world space {
  bounds (0, 0, 0) (2, 2, 2)
  box crate { at (1.7, 0.3, 0.3) size (0.1, 0.1, 0.1) }
}

robot probe {
  base spatial { body capsule from (-0.1, 0, 0) to (0.1, 0, 0) radius 0.05 }
}

problem {
  start (sx, sy, sz, sr, sp, sw)
  goal  (gx, gy, gz, gr, gp, gw)
  sequence direct = probe
  iterations 20000
}
