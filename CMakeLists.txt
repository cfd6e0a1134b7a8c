cmake_minimum_required(VERSION 3.25)
project(qsplan VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "" FORCE)
endif()

option(QSPLAN_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(QSPLAN_NATIVE_ARCH "Opt in to -march=native (the default build runs on any x86-64)" OFF)
option(QSPLAN_FUZZ "Build the libFuzzer targets (clang only)" OFF)
option(QSPLAN_WITH_OMPL "Build the OMPL comparison tool and its tests (OFF: without OMPL; ON and OMPL missing: configure error)" ON)

# Warnings everywhere; no FMA contraction so that every build, whatever its instruction set,
# computes the same bits and so the same collision verdicts.
add_compile_options(-Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion
                    -ffp-contract=off)
if(QSPLAN_NATIVE_ARCH)
  add_compile_options(-march=native)
endif()
if(QSPLAN_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Threads REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(fcl REQUIRED)
find_package(doctest REQUIRED)
find_path(TL_EXPECTED_INCLUDE tl/expected.hpp REQUIRED)

add_subdirectory(engine)
add_subdirectory(dsl)
add_subdirectory(tools)

enable_testing()
add_subdirectory(tests)
