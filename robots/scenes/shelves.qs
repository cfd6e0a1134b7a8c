# Two shelves and a pillar around a fixed arm at the origin (used by kuka_iiwa.qs). Shelf A
# stands in front of the arm (+x), shelf B to its right (-y); each has three compartments, the
# middle one at the height of the arm's shoulder (0.36 m), `cell` high, `depth` deep. A pillar
# stands between the shelves and a crate on the floor behind the arm.
let cell = 0.7       # inner height of the middle compartments (the arm's links: radius <= 0.09)
let depth = 0.2      # how deep the shelves are
let front = 1.06 - depth   # the front of each shelf: its back wall is just behind the gripper
let board = 0.03     # board thickness
let shelf_w = 0.7    # inner width of each shelf

world space {
  bounds (-1.5, -1.5, -0.1) (1.5, 1.5, 1.6)
  box floor { at (0, 0, -0.05) size (3, 3, 0.08) }

  # shelf A, in front (+x)
  box a_mid_lo { at (front + depth / 2, 0, 0.36 - cell / 2 - board / 2) size (depth, shelf_w, board) }
  box a_mid_hi { at (front + depth / 2, 0, 0.36 + cell / 2 + board / 2) size (depth, shelf_w, board) }
  box a_top    { at (front + depth / 2, 0, 1.3) size (depth, shelf_w, board) }
  box a_side_l { at (front + depth / 2,  (shelf_w + board) / 2, 0.65) size (depth, board, 1.3) }
  box a_side_r { at (front + depth / 2, -(shelf_w + board) / 2, 0.65) size (depth, board, 1.3) }
  box a_back   { at (front + depth + board / 2, 0, 0.65) size (board, shelf_w + 2 * board, 1.3) }

  # shelf B, to the right (-y)
  box b_mid_lo { at (0, -(front + depth / 2), 0.36 - cell / 2 - board / 2) size (shelf_w, depth, board) }
  box b_mid_hi { at (0, -(front + depth / 2), 0.36 + cell / 2 + board / 2) size (shelf_w, depth, board) }
  box b_top    { at (0, -(front + depth / 2), 1.3) size (shelf_w, depth, board) }
  box b_side_l { at ( (shelf_w + board) / 2, -(front + depth / 2), 0.65) size (board, depth, 1.3) }
  box b_side_r { at (-(shelf_w + board) / 2, -(front + depth / 2), 0.65) size (board, depth, 1.3) }
  box b_back   { at (0, -(front + depth + board / 2), 0.65) size (shelf_w + 2 * board, board, 1.3) }

  # the pillar between the shelves, and a crate behind the arm
  box pillar { at (0.75, -0.75, 0.8) size (0.16, 0.16, 1.6) }
  box crate  { at (-0.6, 0.4, 0.2) size (0.4, 0.5, 0.4) }
}
