# The qsplan command, benchmarks, fuzz targets.
add_subdirectory(common)
add_subdirectory(scenes)

add_executable(qsplan
  qsplan/main.cpp
  qsplan/cmd_check.cpp
  qsplan/cmd_plan.cpp
  qsplan/cmd_verify.cpp
  qsplan/cmd_render.cpp
  qsplan/render_html.cpp
  qsplan/viewer_data.cpp
  qsplan/render_svg.cpp
  qsplan/content_box.cpp
  qsplan/cmd_bench.cpp
  qsplan/endpoints.cpp
  qsplan/interrupt.cpp
)
target_link_libraries(qsplan PRIVATE qs_bench qs_tool_common qs_dsl qs_engine qs_fcl nlohmann_json::nlohmann_json)
# The viewer page's own HTML and JavaScript (render_html.cpp), compiled in as strings; editing
# them re-runs CMake. three.js is not among them: it is read from libjs-three when a page is made.
set(QS_VIEWER_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/qsplan/viewer/page.html ${CMAKE_CURRENT_SOURCE_DIR}/qsplan/viewer/viewer.js)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${QS_VIEWER_SOURCES}
             ${CMAKE_CURRENT_SOURCE_DIR}/qsplan/viewer/viewer_assets.hpp.in)
file(READ ${CMAKE_CURRENT_SOURCE_DIR}/qsplan/viewer/page.html QS_VIEWER_PAGE)
file(READ ${CMAKE_CURRENT_SOURCE_DIR}/qsplan/viewer/viewer.js QS_VIEWER_SCRIPT)
configure_file(qsplan/viewer/viewer_assets.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/generated/tools/qsplan/viewer_assets.hpp @ONLY)
target_include_directories(qsplan PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)

# `qsplan bench` (docs/bench.md): enumeration, sweeps, runs log, stats, OMPL log, plots, pool.
add_library(qs_bench STATIC
  bench/enumerate.cpp
  bench/sweep.cpp
  bench/record.cpp
  bench/jsonl.cpp
  bench/stats.cpp
  bench/ompl_log.cpp
  bench/plots.cpp
  bench/runner.cpp
  bench/execute.cpp
  bench/plan.cpp
  bench/outputs.cpp
  bench/report.cpp
)
# qs_tool_common: the bench writes its outputs whole and re-checks OMPL's paths as `qsplan verify` does.
target_link_libraries(qs_bench PUBLIC qs_tool_common qs_dsl qs_engine qs_fcl nlohmann_json::nlohmann_json)

# Nearest-neighbour query benchmark (BENCHMARKS.md, "Nearest neighbours").
add_executable(bench_nn bench_nn.cpp)
target_link_libraries(bench_nn PRIVATE qs_nearest qs_tool_common)

# Collision throughput, native vs FCL (BENCHMARKS.md, "Collision throughput").
add_executable(bench_collision bench_collision.cpp)
target_link_libraries(bench_collision PRIVATE qs_collision qs_fcl qs_dsl qs_toy_models qs_tool_common)

# Distance throughput, the native clearance query vs FCL's distance (BENCHMARKS.md, "Certified motion").
add_executable(bench_distance bench_distance.cpp)
target_link_libraries(bench_distance PRIVATE qs_engine qs_fcl qs_dsl)

# The OMPL comparison tool (issue 5), from Debian's libompl-dev (tools/install-deps.sh installs it).
# Its absence is a configure error, so that its tests (test_ompl_bridge, bench_vs_ompl_test) never
# vanish unnoticed; -DQSPLAN_WITH_OMPL=OFF builds without it on purpose. OMPL's own
# omplConfig.cmake names Boost libraries a bare machine lacks, so link its library directly.
if(QSPLAN_WITH_OMPL)
  find_library(OMPL_LIB ompl)
  find_path(OMPL_INCLUDE ompl/config.h PATHS /usr/include/ompl-1.5)
  find_path(BOOST_INCLUDE boost/version.hpp)
  find_path(OMPL_EIGEN_INCLUDE Eigen/Core PATH_SUFFIXES eigen3)  # OMPL's headers include Eigen
  if(OMPL_LIB AND OMPL_INCLUDE AND BOOST_INCLUDE AND OMPL_EIGEN_INCLUDE)
    add_library(qs_ompl_bridge STATIC ompl/spaces.cpp)
    # SYSTEM: OMPL's and Boost's headers are not warning-free under the project's warnings.
    target_include_directories(qs_ompl_bridge SYSTEM PUBLIC ${OMPL_INCLUDE} ${BOOST_INCLUDE} ${OMPL_EIGEN_INCLUDE})
    target_link_libraries(qs_ompl_bridge PUBLIC qs_engine ${OMPL_LIB})
    add_executable(qsplan_ompl ompl/main.cpp)
    target_link_libraries(qsplan_ompl PRIVATE qs_ompl_bridge qs_tool_common qs_dsl qs_fcl nlohmann_json::nlohmann_json)
  else()
    message(FATAL_ERROR "OMPL not found (library: ${OMPL_LIB}, headers: ${OMPL_INCLUDE}, Boost: ${BOOST_INCLUDE}, "
                        "Eigen: ${OMPL_EIGEN_INCLUDE}): install libompl-dev (tools/install-deps.sh), or configure "
                        "with -DQSPLAN_WITH_OMPL=OFF to build without the OMPL comparison and its tests")
  endif()
endif()

# The .qs front end: fuzz target (tools/fuzz) and benchmark (BENCHMARKS.md, "Front end").
add_subdirectory(fuzz)
add_executable(bench_frontend bench_frontend.cpp)
target_link_libraries(bench_frontend PRIVATE qs_dsl qs_tool_common)
