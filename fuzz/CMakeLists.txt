# libFuzzer targets for the scenario loader and the --set parser (clang only).
#
# Two ways to build them:
#  - inside the main project (preset "asan": clang, ASan + UBSan,
#    -DBIPED_BUILD_FUZZ=ON): every biped source is already compiled with
#    -fsanitize=fuzzer-no-link,address,undefined, the targets link biped_lib
#    (one sanitizer build serves the tests and the fuzzers: what CI runs);
#  - standalone (fuzz/run.sh without FUZZ_BIN_DIR, or `make fuzz`): this file
#    as its own project, compiling only what the loader needs.
cmake_minimum_required(VERSION 3.25)
if(NOT TARGET biped_lib)
  project(biped_fuzz LANGUAGES CXX)
  set(CMAKE_CXX_STANDARD 20)
  set(CMAKE_CXX_STANDARD_REQUIRED ON)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "the fuzz targets need clang (libFuzzer): -DCMAKE_CXX_COMPILER=clang++")
  endif()
  find_package(Eigen3 3.4 REQUIRED NO_MODULE)
  find_package(yaml-cpp REQUIRED)
  find_package(nlohmann_json 3 REQUIRED)
  find_package(fmt REQUIRED)
  set(BIPED_ROOT ${CMAKE_CURRENT_SOURCE_DIR}/..)
  # Only what the scenario loader links against (model -> sim, and io/scenario_yaml).
  file(GLOB BIPED_SOURCES CONFIGURE_DEPENDS ${BIPED_ROOT}/src/model/*.cpp ${BIPED_ROOT}/src/plant/*.cpp
       ${BIPED_ROOT}/src/gait/*.cpp ${BIPED_ROOT}/src/control/*.cpp ${BIPED_ROOT}/src/sim/*.cpp)
  list(APPEND BIPED_SOURCES ${BIPED_ROOT}/src/io/scenario_yaml.cpp)
  set(SAN -fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer -g -O1)
  add_library(biped_fuzz_lib STATIC ${BIPED_SOURCES})
  target_include_directories(biped_fuzz_lib PUBLIC ${BIPED_ROOT}/include)
  target_link_libraries(biped_fuzz_lib PUBLIC Eigen3::Eigen yaml-cpp nlohmann_json::nlohmann_json fmt::fmt)
  target_compile_definitions(biped_fuzz_lib PUBLIC BIPED_VERSION="fuzz" BIPED_GIT_REVISION="fuzz" BIPED_BUILD_TYPE="fuzz")
  target_compile_options(biped_fuzz_lib PUBLIC ${SAN} -fsanitize=fuzzer-no-link)
  target_link_options(biped_fuzz_lib PUBLIC -fsanitize=address,undefined)
  set(BIPED_FUZZ_LIB biped_fuzz_lib)
else()
  set(BIPED_FUZZ_LIB biped_lib)
endif()

foreach(t fuzz_scenario_yaml fuzz_apply_override)
  add_executable(${t} ${t}.cpp)
  target_link_libraries(${t} PRIVATE ${BIPED_FUZZ_LIB})
  target_compile_options(${t} PRIVATE -fsanitize=fuzzer)
  target_link_options(${t} PRIVATE -fsanitize=fuzzer)
endforeach()
