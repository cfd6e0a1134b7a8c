# core: what every room shares (model, math, spaces, kinematics, rng, SIMD dispatch, expected).
add_library(qs_core STATIC
  space.cpp
  sweep.cpp
  kinematics.cpp
  simd.cpp
)
if(QS_WIDE_LANES)
  target_compile_definitions(qs_core PRIVATE QS_WIDE_LANES=1)
endif()
target_include_directories(qs_core PUBLIC ${PROJECT_SOURCE_DIR} ${TL_EXPECTED_INCLUDE})
target_link_libraries(qs_core PUBLIC Threads::Threads)
set_target_properties(qs_core PROPERTIES LINKER_LANGUAGE CXX)
