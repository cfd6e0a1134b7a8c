# Hand-built models (toy robots, random obstacles, the collision scenes) for the engine's tests
# and the collision benchmark: scenes without the .qs compiler, and without test support.
add_library(qs_toy_models STATIC toy_models.cpp)
target_link_libraries(qs_toy_models PUBLIC qs_core)
set_target_properties(qs_toy_models PROPERTIES LINKER_LANGUAGE CXX)
