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
# Labels (ctest -L / -LE, the presets `fast` and `asan`): `unit` for the model, the laws and the
# loaders tested in process; `cli` for suites that run the biped program; `engine` for everything
# else (runs, walks, campaigns in process): the last group is "not in another", so a new suite is
# always discovered once, and a suite in two lists is an error at ctest time (the same test added
# twice). `slow`, besides its kind, for tests over about 10 s.
include(${CMAKE_CURRENT_SOURCE_DIR}/labels.cmake)
string(JOIN ":" biped_unit ${BIPED_TESTS_UNIT})
string(JOIN ":" biped_cli ${BIPED_TESTS_CLI})
gtest_discover_tests(biped_tests DISCOVERY_TIMEOUT 60 TEST_FILTER "${biped_unit}" PROPERTIES LABELS unit)
gtest_discover_tests(biped_tests DISCOVERY_TIMEOUT 60 TEST_FILTER "${biped_cli}" PROPERTIES LABELS cli)
gtest_discover_tests(biped_tests DISCOVERY_TIMEOUT 60 TEST_FILTER "*-${biped_unit}:${biped_cli}" PROPERTIES LABELS engine)
# The slow ones get a second label when ctest reads the tests (a discovered test's
# properties cannot hold a list): this file runs after the discovered tests' files.
set(biped_slow_labels "")
foreach(t IN LISTS BIPED_TESTS_SLOW_ENGINE)
  string(APPEND biped_slow_labels "set_tests_properties([==[${t}]==] PROPERTIES LABELS \"engine;slow\")\n")
endforeach()
foreach(t IN LISTS BIPED_TESTS_SLOW_CLI)
  string(APPEND biped_slow_labels "set_tests_properties([==[${t}]==] PROPERTIES LABELS \"cli;slow\")\n")
endforeach()
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/slow_labels.cmake "${biped_slow_labels}")
set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES ${CMAKE_CURRENT_BINARY_DIR}/slow_labels.cmake)

# The README's deterministic numbers recomputed by the shipped commands (scripts/docs_check.py).
find_package(Python3 COMPONENTS Interpreter)
if(Python3_Interpreter_FOUND)
  add_test(NAME docs_check COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/scripts/docs_check.py
                                   --biped $<TARGET_FILE:biped>)
  set_tests_properties(docs_check PROPERTIES LABELS cli)
endif()

# biped view's pages in headless Chromium (tests/browser/view_browser.py, a DevTools
# client over a pipe: the standard library only): every kind of output folder, and
# the 50-step walk's page measured (< 5 MB, drawn in < 2 s). Skipped (77) without
# /usr/bin/chromium (scripts/install-deps.sh installs it).
if(Python3_Interpreter_FOUND)
  add_test(NAME view_browser COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/tests/browser/view_browser.py
                                     --biped $<TARGET_FILE:biped> --source ${PROJECT_SOURCE_DIR})
  add_test(NAME view_browser_walk50 COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/tests/browser/view_browser.py
                                            --biped $<TARGET_FILE:biped> --source ${PROJECT_SOURCE_DIR} --walk50)
  set_tests_properties(view_browser view_browser_walk50 PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 600 LABELS "cli;slow")
endif()
