# Helpers the tools share and the engine does not need: whole-or-nothing file output, reading a
# result file's path back, the trees file (planner trees as points and edges), command-line
# numbers, values and usage errors.
add_library(qs_tool_common STATIC
  atomic_file.cpp
  path_json.cpp
  cli_args.cpp
  json_file.cpp
  tree_sample.cpp
  trees_json.cpp
)
target_link_libraries(qs_tool_common PUBLIC qs_core nlohmann_json::nlohmann_json)
set_target_properties(qs_tool_common PROPERTIES LINKER_LANGUAGE CXX)
