# One library; each module (model, plant, gait, control, sim, io, ...) is a folder.
# Dependencies flow one way: model -> plant/gait -> control -> sim -> io.
file(GLOB_RECURSE BIPED_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(biped_lib STATIC ${BIPED_SOURCES})
target_include_directories(biped_lib PUBLIC ${PROJECT_SOURCE_DIR}/include)
target_link_libraries(biped_lib PUBLIC Eigen3::Eigen yaml-cpp nlohmann_json::nlohmann_json fmt::fmt)
target_compile_definitions(biped_lib PUBLIC
  BIPED_VERSION="${PROJECT_VERSION}"
  BIPED_GIT_REVISION="${BIPED_GIT_REVISION}"
  BIPED_BUILD_TYPE="${CMAKE_BUILD_TYPE}")
