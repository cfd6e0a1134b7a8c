# The front end's fuzz target (docs/fuzzing.md). Every build makes the replay program, which runs
# the target over its corpus as a test; QSPLAN_FUZZ=ON (clang) also makes the libFuzzer binary.
add_executable(fuzz_frontend_replay fuzz_frontend.cpp replay_main.cpp)
target_link_libraries(fuzz_frontend_replay PRIVATE qs_dsl)

if(QSPLAN_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "QSPLAN_FUZZ needs clang (e.g. -DCMAKE_CXX_COMPILER=clang++-14)")
  endif()
  # Its own copy of the dsl, instrumented for coverage and sanitizers.
  add_library(qs_dsl_fuzz STATIC ${QS_DSL_SOURCES})
  target_include_directories(qs_dsl_fuzz PUBLIC ${PROJECT_SOURCE_DIR} ${TL_EXPECTED_INCLUDE})
  target_compile_options(qs_dsl_fuzz PUBLIC -fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer
                         -fno-sanitize-recover=undefined -g)
  add_executable(fuzz_frontend fuzz_frontend.cpp)
  target_link_libraries(fuzz_frontend PRIVATE qs_dsl_fuzz)
  target_compile_options(fuzz_frontend PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_options(fuzz_frontend PRIVATE -fsanitize=fuzzer,address,undefined)
endif()
