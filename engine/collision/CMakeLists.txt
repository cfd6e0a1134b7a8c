# collision: the native checker (its scene, scalar query and lane model), its broad and narrow
# phases, self pairs and lane path.
add_library(qs_collision STATIC
  narrowphase.cpp
  broadphase.cpp
  self_pairs.cpp
  scene.cpp
  scene_near.cpp
  scene_pairs.cpp
  first_link.cpp
  lane_model.cpp
  collision.cpp
  describe.cpp
  collision_lanes_sse2.cpp
  grown_model.cpp
  shape_distance.cpp
  clearance.cpp
)
if(QS_WIDE_LANES)
  target_sources(qs_collision PRIVATE collision_lanes_avx2.cpp collision_lanes_avx512.cpp)
  # The lane units neither throw nor unwind: without exceptions they emit no personality
  # reference (a weak symbol that tests/lanes_symbols_test.sh refuses), which the sanitizer
  # build's landing pads otherwise bring.
  set_source_files_properties(collision_lanes_avx2.cpp PROPERTIES COMPILE_OPTIONS "-mavx2;-fno-exceptions")
  set_source_files_properties(collision_lanes_avx512.cpp PROPERTIES COMPILE_OPTIONS "-mavx512f;-fno-exceptions")
  target_compile_definitions(qs_collision PRIVATE QS_WIDE_LANES=1)
endif()
set_source_files_properties(collision_lanes_sse2.cpp PROPERTIES COMPILE_OPTIONS "-fno-exceptions")
target_link_libraries(qs_collision PUBLIC qs_core)
set_target_properties(qs_collision PROPERTIES LINKER_LANGUAGE CXX)

# The FCL reference checker lives in its own library so that only its users pay for FCL and Eigen.
add_library(qs_fcl STATIC
  fcl_checker.cpp
  certified_checker.cpp
)
target_link_libraries(qs_fcl PUBLIC qs_collision fcl)
set_target_properties(qs_fcl PROPERTIES LINKER_LANGUAGE CXX)
