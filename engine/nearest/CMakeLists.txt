# nearest: the nearest-neighbour index over a space, and its key kernels.
add_library(qs_nearest STATIC
  kd_tree.cpp
  search.cpp
  nearest_keys_sse2.cpp
)
if(QS_WIDE_LANES)
  target_sources(qs_nearest PRIVATE nearest_keys_avx2.cpp)
  set_source_files_properties(nearest_keys_avx2.cpp PROPERTIES COMPILE_OPTIONS "-mavx2")
  target_compile_definitions(qs_nearest PRIVATE QS_WIDE_LANES=1)
endif()
target_link_libraries(qs_nearest PUBLIC qs_core)
set_target_properties(qs_nearest PROPERTIES LINKER_LANGUAGE CXX)
