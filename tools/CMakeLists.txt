# The qsplan command, benchmarks, fuzz targets.
add_executable(qsplan
  qsplan/main.cpp
  qsplan/cmd_check.cpp
  qsplan/cmd_plan.cpp
  qsplan/cmd_verify.cpp
  qsplan/cmd_render.cpp
  qsplan/cmd_bench.cpp
)
target_link_libraries(qsplan PRIVATE qs_dsl qs_engine qs_fcl nlohmann_json::nlohmann_json)
