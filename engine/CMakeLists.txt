# The engine, one room (folder, library) per concern. A room may use only the rooms to its left:
#   core  <-  collision, nearest  <-  planner
# core: the flat model, math, spaces, kinematics, random numbers, SIMD dispatch, expected.
# collision: the native checker (broad and narrow phase, lanes), FCL and the certified checker.
# nearest: the nearest-neighbour index and its key kernels.
# planner: QRRT, its trees, fibers, edge validation and paths; generic over a checker, so it
# links no collision library (engine/planner/qrrt.hpp states what a checker must provide).
# The engine knows neither the .qs front end (dsl/) nor the tools.
if(CMAKE_SYSTEM_PROCESSOR MATCHES "^(x86_64|AMD64|amd64)$")
  # The collision checker's lane path and the nearest index's key kernel for wider registers, one
  # translation unit per instruction set, entered only after a run-time CPU check (simd.cpp,
  # collision/collision.cpp, nearest/search.cpp): the rest of the build, and so the program on a
  # CPU without them, stays plain x86-64.
  set(QS_WIDE_LANES ON)
else()
  set(QS_WIDE_LANES OFF)
endif()

add_subdirectory(core)
add_subdirectory(collision)
add_subdirectory(nearest)
add_subdirectory(planner)

# The whole engine for its users (tools, tests); FCL stays out (qs_fcl) so that only its users pay.
add_library(qs_engine INTERFACE)
target_link_libraries(qs_engine INTERFACE qs_core qs_collision qs_nearest qs_planner)
