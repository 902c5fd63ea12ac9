cmake_minimum_required(VERSION 3.25)
project(biped VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(BIPED_BUILD_TESTS "Build the GoogleTest suite" ON)
option(BIPED_BUILD_BENCH "Build the Google Benchmark suite" OFF)
option(BIPED_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(fmt REQUIRED)

add_compile_options(-Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion)
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  # GCC 12 reports false -Wrestrict positives inside libstdc++ string concatenation.
  add_compile_options(-Wno-restrict)
endif()
if(BIPED_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

# Revision baked into results (summary.json) so a run can be traced to its code.
execute_process(COMMAND git rev-parse --short=12 HEAD WORKING_DIRECTORY ${CMAKE_SOURCE_DIR}
                OUTPUT_VARIABLE BIPED_GIT_REVISION OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT BIPED_GIT_REVISION)
  set(BIPED_GIT_REVISION "unknown")
endif()

add_subdirectory(src)
add_subdirectory(apps/biped)
add_subdirectory(tools/analysis)
if(BIPED_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(BIPED_BUILD_BENCH)
  add_subdirectory(bench)
endif()
