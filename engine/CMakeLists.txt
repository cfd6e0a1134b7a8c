# The engine: flat model, kinematics, collision, trees, neighbours, QRRT, paths.
add_library(qs_engine STATIC
  space.cpp
  sweep.cpp
  fiber.cpp
  fiber_base.cpp
  path.cpp
  qrrt.cpp
  atomic_file.cpp
  nearest.cpp
  nearest_keys_sse2.cpp
  simd.cpp
  kinematics.cpp
  narrowphase.cpp
  broadphase.cpp
  self_pairs.cpp
  collision.cpp
  collision_lanes_sse2.cpp
  grown_model.cpp
)
# The collision checker's lane path and the nearest index's key kernel for wider registers, one
# translation unit per instruction set, entered only after a run-time CPU check (collision.cpp,
# nearest.cpp): the rest of the build, and so the program on a CPU without them, stays plain x86-64.
if(CMAKE_SYSTEM_PROCESSOR MATCHES "^(x86_64|AMD64|amd64)$")
  target_sources(qs_engine PRIVATE collision_lanes_avx2.cpp collision_lanes_avx512.cpp nearest_keys_avx2.cpp)
  set_source_files_properties(nearest_keys_avx2.cpp PROPERTIES COMPILE_OPTIONS "-mavx2")
  # The lane units neither throw nor unwind: without exceptions they emit no personality
  # reference (a weak symbol that tests/lanes_symbols_test.sh refuses), which the sanitizer
  # build's landing pads otherwise bring.
  set_source_files_properties(collision_lanes_avx2.cpp PROPERTIES COMPILE_OPTIONS "-mavx2;-fno-exceptions")
  set_source_files_properties(collision_lanes_avx512.cpp PROPERTIES COMPILE_OPTIONS "-mavx512f;-fno-exceptions")
  target_compile_definitions(qs_engine PRIVATE QS_WIDE_LANES=1)
endif()
set_source_files_properties(collision_lanes_sse2.cpp PROPERTIES COMPILE_OPTIONS "-fno-exceptions")
target_include_directories(qs_engine PUBLIC ${PROJECT_SOURCE_DIR} ${TL_EXPECTED_INCLUDE})
target_link_libraries(qs_engine PUBLIC Threads::Threads)
set_target_properties(qs_engine PROPERTIES LINKER_LANGUAGE CXX)

# The FCL reference checker lives in its own library so that only its users pay for FCL and Eigen.
add_library(qs_fcl STATIC
  fcl_checker.cpp
  certified_checker.cpp
)
target_link_libraries(qs_fcl PUBLIC qs_engine fcl)
set_target_properties(qs_fcl PROPERTIES LINKER_LANGUAGE CXX)
