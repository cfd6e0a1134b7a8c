let width = 0.2
let alpha = 0.115
let half = (3 - alpha) / 2      # + - * / and parentheses, unary minus
let turn = 90 deg               # `deg` multiplies by pi/180; `rad` is accepted and does nothing
let r = sqrt(2) * cos(pi / 4)   # pi, sqrt, sin, cos, tan, abs, min, max
let m = max(width, r, 0.1)      # min and max take two or more arguments
