# The scene shared by planar_arm_5/6/7/8.qs: a fixed-base planar arm stands at the bottom of a
# narrow well (inner half width `well`, walls `well_h` high above the base) with a block hanging
# over the well (underside at `cap_y`, half width `cap_w`). The arm starts straight up out of
# the well and bent flat to the right just above it, and must end bent flat to the left: its
# outer links swing over the well in the gap between the well's top and the block, while the
# links in the well stay upright. (Calibration in EXPERIMENTS.md. Two scenes were tried first
# and dropped because no sequence, RRT included, solved the 8-link arm within 10-20 s: a room
# with two narrow doors, the arm stretched through one door at the start and the other at the
# goal; and walls with slits the arm had to thread.)
let well = 0.25      # inner half width of the well (a link is a capsule of radius 0.04)
let well_h = 1.4     # height of the well's walls above the base
let cap_y = 2.6      # underside of the block over the well
let cap_w = 1.2      # half width of the block over the well

world plane {
  bounds (-4.5, -1.5) (4.5, 4.5)
  box well_l { at (-well - 0.5, (well_h - 1.5) / 2) size (1.0, well_h + 1.5) }
  box well_r { at ( well + 0.5, (well_h - 1.5) / 2) size (1.0, well_h + 1.5) }
  box floor  { at (0, -1.0) size (2 * well, 0.2) }
  box cap    { at (0, cap_y + 0.3) size (2 * cap_w, 0.6) }
}
