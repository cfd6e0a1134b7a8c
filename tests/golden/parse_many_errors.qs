# golden: parse many errors
let a0 = )
let a1 = )
let a2 = )
let a3 = )
let a4 = )
let a5 = )
let a6 = )
let a7 = )
let a8 = )
let a9 = )
let a10 = )
let a11 = )
let a12 = )
let a13 = )
let a14 = )
let a15 = )
let a16 = )
let a17 = )
let a18 = )
let a19 = )
let a20 = )
let a21 = )
let a22 = )
let a23 = )
let a24 = )
world plane {
  bounds (-3, -3) (3, 3)
  box wall { at (0, 0) size (0.2, 1) }
}
robot snake {
  base planar {
    body disk 0.1
    next 0.1
  }
  link l1 {
    joint revolute (-90 deg, 90 deg)
    body capsule 0.4 radius 0.04
  }
}
problem {
  start (-2, 0, 0, 0)
  goal (2, 0, 0, 0)
}
