find_package(GTest REQUIRED)
file(GLOB BIPED_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
add_executable(biped_tests ${BIPED_TEST_SOURCES})
target_link_libraries(biped_tests PRIVATE biped_lib GTest::gtest GTest::gtest_main)
target_compile_definitions(biped_tests PRIVATE
  BIPED_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  BIPED_CLI="$<TARGET_FILE:biped>")
add_dependencies(biped_tests biped)
if(BIPED_PCH)
  target_precompile_headers(biped_tests PRIVATE <gtest/gtest.h> <Eigen/Dense> <fmt/format.h> <nlohmann/json.hpp>
                            <yaml-cpp/yaml.h> <string> <vector>)
endif()
include(GoogleTest)
gtest_discover_tests(biped_tests DISCOVERY_TIMEOUT 60)

# The README's deterministic numbers recomputed by the shipped commands (scripts/docs_check.py).
find_package(Python3 COMPONENTS Interpreter)
if(Python3_Interpreter_FOUND)
  add_test(NAME docs_check COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/scripts/docs_check.py
                                   --biped $<TARGET_FILE:biped>)
endif()
