# planner: QRRT (Orthey & Toussaint, ISRR 2019), its trees, fibers, edge validation and paths.
add_library(qs_planner STATIC
  fiber.cpp
  fiber_base.cpp
  path.cpp
  portfolio.cpp
  qrrt.cpp
  sequences.cpp
)
target_link_libraries(qs_planner PUBLIC qs_core qs_nearest Threads::Threads)
set_target_properties(qs_planner PROPERTIES LINKER_LANGUAGE CXX)
