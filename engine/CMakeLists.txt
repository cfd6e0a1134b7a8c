# The engine: flat model, kinematics, collision, trees, neighbours, QRRT, paths.
add_library(qs_engine STATIC
  space.cpp
  fiber.cpp
  fiber_base.cpp
  path.cpp
  qrrt.cpp
  atomic_file.cpp
  nearest.cpp
  kinematics.cpp
  narrowphase.cpp
  broadphase.cpp
  collision.cpp
)
target_include_directories(qs_engine PUBLIC ${PROJECT_SOURCE_DIR} ${TL_EXPECTED_INCLUDE})
target_link_libraries(qs_engine PUBLIC Threads::Threads)
set_target_properties(qs_engine PROPERTIES LINKER_LANGUAGE CXX)

# The FCL reference checker lives in its own library so that only its users pay for FCL and Eigen.
add_library(qs_fcl STATIC
  fcl_checker.cpp
)
target_link_libraries(qs_fcl PUBLIC qs_engine fcl)
set_target_properties(qs_fcl PROPERTIES LINKER_LANGUAGE CXX)
