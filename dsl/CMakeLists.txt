# The .qs front end: text -> tokens -> syntax tree -> checked model (engine/core/model.hpp).
set(QS_DSL_SOURCES
  ${CMAKE_CURRENT_SOURCE_DIR}/source.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/lexer.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/parser.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/printer.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/check_files.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/check_values.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/check_world.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/check_robot.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/check_quotients.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/check_problem.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/compile.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/frontend.cpp
)
# The fuzz build compiles the same sources with its own instrumentation (tools/fuzz).
set(QS_DSL_SOURCES ${QS_DSL_SOURCES} PARENT_SCOPE)
add_library(qs_dsl STATIC ${QS_DSL_SOURCES})
target_link_libraries(qs_dsl PUBLIC qs_core)
set_target_properties(qs_dsl PROPERTIES LINKER_LANGUAGE CXX)
