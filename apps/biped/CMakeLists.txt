file(GLOB BIPED_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(biped ${BIPED_CLI_SOURCES})
target_link_libraries(biped PRIVATE biped_lib CLI11::CLI11)
if(BIPED_PCH)
  target_precompile_headers(biped PRIVATE <CLI/CLI.hpp> <Eigen/Dense> <fmt/format.h> <nlohmann/json.hpp>
                            <yaml-cpp/yaml.h> <string> <vector>)
endif()
