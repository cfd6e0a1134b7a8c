# doctest suites, one executable per suite, registered with CTest.
function(qs_test name)
  cmake_parse_arguments(T "" "LABEL" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_LIBS} doctest::doctest)
  target_compile_definitions(${name} PRIVATE QS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_test(NAME ${name} COMMAND ${name} WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  if(T_LABEL)
    set_tests_properties(${name} PROPERTIES LABELS ${T_LABEL})
  endif()
endfunction()

# Hand-built models for engine tests that must not depend on the compiler: qs_toy_models
# (tools/scenes/, which the collision benchmark shares).

# Generated problems (issue 15): the generator, its independent re-check (own kinematics and FCL
# shapes) and the pipeline runner; a library so that the property and oracle tests share them.
add_library(qs_problem_gen STATIC support/problem_gen.cpp support/problem_check.cpp support/model_equal.cpp
            support/problem_run.cpp)
target_link_libraries(qs_problem_gen PUBLIC qs_dsl qs_engine qs_fcl)

# Kinematics and collision (col): unit tests and the native-vs-FCL differential test.
qs_test(test_kinematics SOURCES test_kinematics.cpp LIBS qs_core qs_toy_models LABEL unit)
# Collision, one suite per part of the room: narrow phase, broad phases, the native checker
# (against an all-pairs reference), self-pair proofs.
qs_test(test_narrowphase SOURCES test_narrowphase.cpp LIBS qs_collision LABEL unit)
qs_test(test_broadphase SOURCES test_broadphase.cpp support/bvh.cpp LIBS qs_collision LABEL unit)
qs_test(test_native_checker SOURCES test_native_checker.cpp support/collision_reference.cpp
        LIBS qs_collision qs_fcl qs_toy_models LABEL unit)
qs_test(test_self_pairs SOURCES test_self_pairs.cpp LIBS qs_collision qs_toy_models LABEL unit)
qs_test(test_simd SOURCES test_simd.cpp LIBS qs_engine qs_dsl qs_toy_models LABEL unit)
# The lane path's wide translation units may define nothing but their entry points (a weak
# inline copy built with AVX could replace the plain one program-wide).
add_test(NAME lanes_symbols COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/lanes_symbols_test.sh
         $<TARGET_FILE:qs_collision> $<TARGET_FILE:qs_nearest>)
set_tests_properties(lanes_symbols PROPERTIES LABELS unit)
qs_test(test_differential SOURCES test_differential.cpp LIBS qs_engine qs_fcl qs_dsl qs_toy_models LABEL unit)
qs_test(test_certified SOURCES test_certified.cpp LIBS qs_engine qs_fcl qs_dsl qs_toy_models LABEL unit)

qs_test(test_nearest SOURCES test_nearest.cpp LIBS qs_nearest LABEL unit)
qs_test(test_nearest_leaf SOURCES test_nearest_leaf.cpp LIBS qs_nearest LABEL unit)

# The planner (plan): fibers, edge validation, paths, QRRT; the qsplan command end to end.
qs_test(test_fiber SOURCES test_fiber.cpp LIBS qs_engine qs_toy_models LABEL unit)
qs_test(test_motion SOURCES test_motion.cpp LIBS qs_engine qs_fcl qs_toy_models LABEL unit)
qs_test(test_path SOURCES test_path.cpp LIBS qs_engine qs_toy_models LABEL unit)
qs_test(test_qrrt SOURCES test_qrrt.cpp LIBS qs_engine qs_fcl qs_toy_models LABEL unit)
# Running the qsplan binary from the command-line tests (cli).
add_library(qs_cli_run STATIC support/cli_run.cpp)
target_include_directories(qs_cli_run PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(qs_cli_run PUBLIC nlohmann_json::nlohmann_json)
qs_test(test_plan_cli SOURCES test_plan_cli.cpp LIBS qs_cli_run LABEL cli)
add_dependencies(test_plan_cli qsplan)
target_compile_definitions(test_plan_cli PRIVATE QS_QSPLAN="$<TARGET_FILE:qsplan>")
# The trees file (qsplan --trees) and the pictures (qsplan render: SVG views, trees, bad files).
qs_test(test_trees SOURCES test_trees.cpp LIBS qs_tool_common qs_toy_models LABEL unit)
qs_test(test_render_cli SOURCES test_render_cli.cpp LIBS qs_cli_run LABEL cli)
add_dependencies(test_render_cli qsplan)
target_compile_definitions(test_render_cli PRIVATE QS_QSPLAN="$<TARGET_FILE:qsplan>")
qs_test(test_portfolio SOURCES test_portfolio.cpp LIBS qs_engine qs_fcl qs_toy_models LABEL unit)
# `--sequence auto`, `--restart`, `--threads` end to end (determinism, replay, verify, bench).
add_test(NAME portfolio_cli COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_portfolio_cli.sh $<TARGET_FILE:qsplan>)
set_tests_properties(portfolio_cli PROPERTIES LABELS cli)

if(QSPLAN_WITH_OMPL)  # else configured without OMPL on purpose (-DQSPLAN_WITH_OMPL=OFF)
  qs_test(test_ompl_bridge SOURCES test_ompl_bridge.cpp
          LIBS qs_ompl_bridge qs_toy_models qs_dsl nlohmann_json::nlohmann_json LABEL unit)
  # It also runs the tool as the benchmark will, one process per planning run.
  add_dependencies(test_ompl_bridge qsplan_ompl)
  target_compile_definitions(test_ompl_bridge PRIVATE QS_OMPL_TOOL="$<TARGET_FILE:qsplan_ompl>")
endif()

# Property tests over generated problems (gen): hundreds per run, thousands with QS_GEN_LONG.
qs_test(test_generated SOURCES test_generated.cpp LIBS qs_problem_gen LABEL gen)
target_compile_definitions(test_generated PRIVATE QS_BINARY_DIR="${PROJECT_BINARY_DIR}")
set_tests_properties(test_generated PROPERTIES TIMEOUT 900)
if(QSPLAN_SANITIZE)
  set_tests_properties(test_generated PROPERTIES ENVIRONMENT "QS_TEST_SCALE=0.1")
endif()

# The .qs front end (dsl): unit tests, golden diagnostics, round trip and fuzz replay.
qs_test(test_dsl_frontend SOURCES test_dsl_frontend.cpp LIBS qs_dsl LABEL unit)
qs_test(test_dsl_golden SOURCES test_dsl_golden.cpp LIBS qs_dsl LABEL golden)
qs_test(test_dsl_roundtrip SOURCES test_dsl_roundtrip.cpp ${PROJECT_SOURCE_DIR}/tools/fuzz/fuzz_frontend.cpp LIBS qs_dsl LABEL fuzz)
add_test(NAME fuzz_frontend_replay
         COMMAND fuzz_frontend_replay tools/fuzz/corpus tests/golden tests/qs robots
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(fuzz_frontend_replay PROPERTIES LABELS fuzz)
qs_test(test_docs_examples SOURCES test_docs_examples.cpp LIBS qs_dsl LABEL unit)

if(TARGET qsplan_ompl)
  # OMPL's RRT as an oracle for qsplan's on generated problems (gen).
  qs_test(test_oracle_ompl SOURCES test_oracle_ompl.cpp LIBS qs_problem_gen LABEL gen)
  add_dependencies(test_oracle_ompl qsplan_ompl)
  target_compile_definitions(test_oracle_ompl PRIVATE QS_OMPL_TOOL="$<TARGET_FILE:qsplan_ompl>"
                             QS_BINARY_DIR="${PROJECT_BINARY_DIR}")
  set_tests_properties(test_oracle_ompl PROPERTIES TIMEOUT 900)
  if(QSPLAN_SANITIZE)
    set_tests_properties(test_oracle_ompl PROPERTIES ENVIRONMENT "QS_TEST_SCALE=0.1")
  endif()
endif()

# qsplan bench (tools/bench): units, then the command end to end on tests/bench/tiny.qs.
qs_test(test_bench_enumerate SOURCES test_bench_enumerate.cpp LIBS qs_bench qs_toy_models LABEL unit)
qs_test(test_bench_log SOURCES test_bench_log.cpp LIBS qs_bench LABEL unit)
qs_test(test_bench_stats SOURCES test_bench_stats.cpp LIBS qs_bench LABEL unit)
set_tests_properties(test_bench_enumerate test_bench_log test_bench_stats PROPERTIES LABELS "unit;bench")
foreach(script kill_resume_test shard_test ompl_log_test)
  add_test(NAME bench_${script} COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/bench/${script}.sh $<TARGET_FILE:qsplan>
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(bench_${script} PROPERTIES LABELS "bench" TIMEOUT 120)
endforeach()
# The significance script EXPERIMENTS.md quotes, against textbook values.
add_test(NAME bench_two_sequences COMMAND python3 ${PROJECT_SOURCE_DIR}/tools/scripts/two_sequences.py --self-test)
set_tests_properties(bench_two_sequences PROPERTIES LABELS "bench")
add_test(NAME bench_collision_ab COMMAND python3 ${PROJECT_SOURCE_DIR}/tools/scripts/collision_ab.py --self-test)
set_tests_properties(bench_collision_ab PROPERTIES LABELS "bench")
add_test(NAME bench_tts_ab COMMAND python3 ${PROJECT_SOURCE_DIR}/tools/scripts/tts_ab.py --self-test)
set_tests_properties(bench_tts_ab PROPERTIES LABELS "bench")
if(QSPLAN_WITH_OMPL)
  add_test(NAME bench_vs_ompl_test COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/bench/vs_ompl_test.sh
           $<TARGET_FILE:qsplan> $<TARGET_FILE:qsplan_ompl> WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(bench_vs_ompl_test PROPERTIES LABELS "bench" TIMEOUT 120)
endif()

# Reliability (rel): the bad-input corpus, planner faults, interruption and output files, and
# every bundled robot planned and its path checked by `qsplan verify`. In the sanitizer build
# the scripts drop `ulimit -v` (ASan maps terabytes) and lighten only their heaviest inputs.
add_test(NAME reliability_bad_inputs COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/bad/run_bad.sh $<TARGET_FILE:qsplan>
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
add_test(NAME reliability_faults COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_reliability.sh $<TARGET_FILE:qsplan>
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
add_test(NAME reliability_verify_robots COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_reliability_verify.sh $<TARGET_FILE:qsplan>
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(reliability_bad_inputs reliability_faults reliability_verify_robots PROPERTIES
                     LABELS "reliability" TIMEOUT 1500)
# The output cases that depend on the environment (a user to refuse, a device node to make), each
# its own test, which ctest reports as skipped (exit 77) where the environment cannot run it.
foreach(case readonly-dir char-device)
  add_test(NAME reliability_faults_${case}
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_reliability.sh $<TARGET_FILE:qsplan> --case ${case}
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(reliability_faults_${case} PROPERTIES LABELS "reliability" TIMEOUT 300 SKIP_RETURN_CODE 77)
  if(QSPLAN_SANITIZE)
    set_tests_properties(reliability_faults_${case} PROPERTIES ENVIRONMENT "QS_SANITIZED=1;QS_TEST_SCALE=0.1")
  endif()
endforeach()
if(QSPLAN_SANITIZE)
  set_tests_properties(reliability_bad_inputs reliability_faults reliability_verify_robots PROPERTIES
                       ENVIRONMENT "QS_SANITIZED=1;QS_TEST_SCALE=0.1")
endif()

# The 3D viewer (viewer): each bundled robot's page opened in headless Chromium, its errors,
# pixels, animation and goal state checked, with negative controls (tests/viewer/viewer_test.py).
# The sanitizer build plans fewer robots (QS_SANITIZED=1) and still opens three pages.
add_test(NAME viewer_pages COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/viewer/viewer_test.py $<TARGET_FILE:qsplan>
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(viewer_pages PROPERTIES LABELS "viewer" TIMEOUT 300)
if(QSPLAN_SANITIZE)
  set_tests_properties(viewer_pages PROPERTIES ENVIRONMENT "QS_SANITIZED=1")
endif()

# Certified motions (issue 17): distance bounds against FCL's and a brute force, and random
# edges against a dense check on bundled robots and generated problems.
qs_test(test_clearance SOURCES test_clearance.cpp LIBS qs_engine qs_fcl qs_dsl LABEL unit)
qs_test(test_certify SOURCES test_certify.cpp LIBS qs_problem_gen LABEL unit)
set_tests_properties(test_certify PROPERTIES TIMEOUT 900)
if(QSPLAN_SANITIZE)
  set_tests_properties(test_certify PROPERTIES ENVIRONMENT "QS_TEST_SCALE=0.1")
endif()
