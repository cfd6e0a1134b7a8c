# The .qs front end: text -> tokens -> syntax tree -> checked model (engine/model.hpp).
add_library(qs_dsl STATIC
)
target_link_libraries(qs_dsl PUBLIC qs_engine)
set_target_properties(qs_dsl PROPERTIES LINKER_LANGUAGE CXX)
