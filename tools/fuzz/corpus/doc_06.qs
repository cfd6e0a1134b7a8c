quotients arm {
  R1 = keep 1 links
  R2 = keep l1 l2
  R4 = keep 4 links
}
