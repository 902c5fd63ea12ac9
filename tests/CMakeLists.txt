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

# biped view's pages in headless Chromium (tests/browser/view_browser.py, a DevTools
# client over a pipe: the standard library only): every kind of output folder, and
# the 50-step walk's page measured (< 5 MB, drawn in < 2 s). Skipped (77) without
# /usr/bin/chromium (scripts/install-deps.sh installs it).
if(Python3_Interpreter_FOUND)
  add_test(NAME view_browser COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/tests/browser/view_browser.py
                                     --biped $<TARGET_FILE:biped> --source ${PROJECT_SOURCE_DIR})
  add_test(NAME view_browser_walk50 COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/tests/browser/view_browser.py
                                            --biped $<TARGET_FILE:biped> --source ${PROJECT_SOURCE_DIR} --walk50)
  set_tests_properties(view_browser view_browser_walk50 PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 600)
endif()
