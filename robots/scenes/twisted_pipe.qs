# A corkscrew pipe through a dividing wall (used by spatial_snake.qs). The wall at
# x = -pipe_len / 2 splits the world; its only hole is the mouth of a pipe that runs from there
# to x = pipe_len / 2 while its centre line winds once around the x axis (a helix of radius `coil`): the pipe is
# the only way from the start side to the goal side. The pipe is `segments` short
# square sections of four box walls each; the inner half width is `pipe`. Neighbouring
# sections are offset by less than the wall thickness, so the staircase they form has no holes.
# The world is the pipe plus `room_x` of free room at each end: a bigger room makes every level's
# default range (0.2 x its extent) longer, and every sequence slower (EXPERIMENTS.md).
let pipe = 0.25      # inner half width of the pipe
let coil = 0.1       # radius of the helix the pipe's centre line follows
let segments = 24
let pipe_t = 0.1     # wall thickness of the pipe and of the dividing wall
let pipe_len = 1     # the pipe runs from x = -pipe_len / 2 to x = pipe_len / 2
let seg_len = pipe_len / segments
let room_x = 1.0     # free room beyond each end of the pipe, along x
let room_y = 0.7     # the world's half width in y
let room_lo = -0.4   # the world's floor and ceiling
let room_hi = 1.0

world space {
  bounds (-pipe_len / 2 - room_x, -room_y, room_lo) (pipe_len / 2 + room_x, room_y, room_hi)
  box wall_top   { at (-pipe_len / 2 - pipe_t / 2, 0,  (pipe + 2) / 2) size (pipe_t, 4, 2 - pipe) }
  box wall_bot   { at (-pipe_len / 2 - pipe_t / 2, 0, -(pipe + 2) / 2) size (pipe_t, 4, 2 - pipe) }
  box wall_left  { at (-pipe_len / 2 - pipe_t / 2,  (pipe + 2) / 2, 0) size (pipe_t, 2 - pipe, 2 * pipe) }
  box wall_right { at (-pipe_len / 2 - pipe_t / 2, -(pipe + 2) / 2, 0) size (pipe_t, 2 - pipe, 2 * pipe) }
  for i in 0 .. segments {
    box top { at (-pipe_len / 2 + (i + 0.5) * seg_len, coil * sin(2 * pi * (i + 0.5) / segments),
                  coil * (1 - cos(2 * pi * (i + 0.5) / segments)) + pipe + pipe_t / 2)
              size (seg_len + 0.01, 2 * (pipe + pipe_t), pipe_t) }
    box bot { at (-pipe_len / 2 + (i + 0.5) * seg_len, coil * sin(2 * pi * (i + 0.5) / segments),
                  coil * (1 - cos(2 * pi * (i + 0.5) / segments)) - pipe - pipe_t / 2)
              size (seg_len + 0.01, 2 * (pipe + pipe_t), pipe_t) }
    box left { at (-pipe_len / 2 + (i + 0.5) * seg_len, coil * sin(2 * pi * (i + 0.5) / segments) + pipe + pipe_t / 2,
                   coil * (1 - cos(2 * pi * (i + 0.5) / segments)))
               size (seg_len + 0.01, pipe_t, 2 * pipe) }
    box right { at (-pipe_len / 2 + (i + 0.5) * seg_len, coil * sin(2 * pi * (i + 0.5) / segments) - pipe - pipe_t / 2,
                    coil * (1 - cos(2 * pi * (i + 0.5) / segments)))
                size (seg_len + 0.01, pipe_t, 2 * pipe) }
  }
}
