# One static library per module (a folder of include/biped/ and src/), each
# linked to the modules src/modules.txt lets it use, and compiled against a
# view of the headers that holds only those: a wrong-way include fails to
# build. biped_lib is all of them, for the CLI, the tests and the tools.
file(STRINGS ${CMAKE_CURRENT_SOURCE_DIR}/modules.txt BIPED_MODULE_LINES REGEX "^[a-z_]+:")
set(BIPED_MODULES "")
foreach(line IN LISTS BIPED_MODULE_LINES)
  string(REGEX MATCH "^([a-z_]+):(.*)$" _ "${line}")
  set(module ${CMAKE_MATCH_1})
  string(STRIP "${CMAKE_MATCH_2}" deps)
  separate_arguments(deps)
  # What the module may include: itself and, transitively, what its uses may.
  set(visible ${module})
  foreach(dep IN LISTS deps)
    if(NOT dep IN_LIST BIPED_MODULES)
      message(FATAL_ERROR "src/modules.txt: module '${module}' uses '${dep}', which is not listed above it")
    endif()
    list(APPEND visible ${BIPED_VISIBLE_${dep}})
  endforeach()
  list(REMOVE_DUPLICATES visible)
  set(BIPED_VISIBLE_${module} ${visible})
  list(APPEND BIPED_MODULES ${module})

  set(view ${CMAKE_CURRENT_BINARY_DIR}/include_views/${module})
  file(REMOVE_RECURSE ${view})
  file(MAKE_DIRECTORY ${view}/biped)
  foreach(m IN LISTS visible)
    file(CREATE_LINK ${PROJECT_SOURCE_DIR}/include/biped/${m} ${view}/biped/${m} SYMBOLIC)
  endforeach()

  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/*.cpp)
  list(TRANSFORM deps PREPEND biped_)
  if(NOT sources)  # headers only: nothing to compile; its users' views check its includes
    add_library(biped_${module} INTERFACE)
    target_link_libraries(biped_${module} INTERFACE ${deps})
    continue()
  endif()
  add_library(biped_${module} STATIC ${sources})
  target_include_directories(biped_${module} PRIVATE ${view})
  target_link_libraries(biped_${module} PUBLIC ${deps} Eigen3::Eigen yaml-cpp nlohmann_json::nlohmann_json fmt::fmt)
  target_compile_definitions(biped_${module} PUBLIC BIPED_BUILD_TYPE="${CMAKE_BUILD_TYPE}")
  if(BIPED_PCH AND NOT module STREQUAL "numerics")  # numerics: vector kernels only, compiled without
    # Eigen, fmt, nlohmann-json and yaml-cpp are parsed once for all modules.
    if(module STREQUAL "model")
      target_precompile_headers(biped_model PRIVATE <Eigen/Dense> <fmt/format.h> <nlohmann/json.hpp>
                                <yaml-cpp/yaml.h> <string> <vector>)
    else()
      target_precompile_headers(biped_${module} REUSE_FROM biped_model)
    endif()
  endif()
endforeach()

# biped view's page: uPlot (third_party/uplot/, vendored by scripts/vendor_uplot.sh)
# and the page's own template, CSS and scripts (src/view/web/), embedded in the
# view module as view_assets.cpp, so the CLI needs no file at run time.
file(GLOB BIPED_VIEW_WEB CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/view/web/*.js ${CMAKE_CURRENT_SOURCE_DIR}/view/web/*.css
     ${CMAKE_CURRENT_SOURCE_DIR}/view/web/*.html)
set(BIPED_VIEW_ASSETS ${PROJECT_SOURCE_DIR}/third_party/uplot/uPlot.iife.min.js ${PROJECT_SOURCE_DIR}/third_party/uplot/uPlot.min.css
    ${BIPED_VIEW_WEB})
string(REPLACE ";" "|" BIPED_VIEW_ASSET_LIST "${BIPED_VIEW_ASSETS}")
set(BIPED_VIEW_ASSETS_CPP ${CMAKE_CURRENT_BINARY_DIR}/view_assets.cpp)
add_custom_command(OUTPUT ${BIPED_VIEW_ASSETS_CPP}
  COMMAND ${CMAKE_COMMAND} -DOUT=${BIPED_VIEW_ASSETS_CPP} -DFILES=${BIPED_VIEW_ASSET_LIST}
          -P ${PROJECT_SOURCE_DIR}/cmake/embed_assets.cmake
  DEPENDS ${BIPED_VIEW_ASSETS} ${PROJECT_SOURCE_DIR}/cmake/embed_assets.cmake
  COMMENT "Embedding biped view's page files" VERBATIM)
target_sources(biped_view PRIVATE ${BIPED_VIEW_ASSETS_CPP})
target_include_directories(biped_view PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/view)
set_source_files_properties(${BIPED_VIEW_ASSETS_CPP} PROPERTIES SKIP_PRECOMPILE_HEADERS ON)

# pagmo2 is the tune module's alone (its optimisers), linked where it is used;
# SUNDIALS CVODE the sim module's (the adaptive integrator, sim/adaptive.cpp).
target_link_libraries(biped_tune PRIVATE Pagmo::pagmo)
target_link_libraries(biped_sim PRIVATE SUNDIALS::cvode_shared SUNDIALS::nvecserial_shared
                      SUNDIALS::sunlinsoldense_shared SUNDIALS::sunmatrixdense_shared)
# IPOPT the design module's (the gait design's nonlinear program, design/hzd_design.cpp).
target_link_libraries(biped_design PRIVATE PkgConfig::IPOPT)
# OpenSSL's libcrypto: the SHA-256 of campaign and tune files (campaign/file_hash.cpp).
find_package(OpenSSL REQUIRED COMPONENTS Crypto)
target_link_libraries(biped_campaign PRIVATE OpenSSL::Crypto)

# A folder of sources that is not a listed module would silently not be built.
file(GLOB BIPED_SOURCE_FOLDERS LIST_DIRECTORIES true RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(folder IN LISTS BIPED_SOURCE_FOLDERS)
  if(IS_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/${folder} AND NOT folder IN_LIST BIPED_MODULES)
    message(FATAL_ERROR "src/${folder}/ is not a module of src/modules.txt: add it there with the modules it uses")
  endif()
endforeach()

add_library(biped_lib INTERFACE)
target_include_directories(biped_lib INTERFACE ${PROJECT_SOURCE_DIR}/include)
list(TRANSFORM BIPED_MODULES PREPEND biped_ OUTPUT_VARIABLE BIPED_MODULE_TARGETS)
target_link_libraries(biped_lib INTERFACE ${BIPED_MODULE_TARGETS})

# The version and git revision reach only the file that reports them, so a new
# commit recompiles one file, not the whole project.
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/scenario/results.cpp PROPERTIES COMPILE_DEFINITIONS
  "BIPED_VERSION=\"${PROJECT_VERSION}\";BIPED_GIT_REVISION=\"${BIPED_GIT_REVISION}\"")
# The vectorised exp and sin/cos (and the WNN bank's loop over them, and the
# batch of robots in lanes, sim/batch.cpp) need
# their selects to be blends, not branches, and no fused multiply-add in their
# x86-64-v3 build, so that it rounds exactly as the baseline build
# (numerics/fast_math.hpp, VectorPath).
set(BIPED_VECTOR_KERNELS ${CMAKE_CURRENT_SOURCE_DIR}/numerics/fast_math.cpp ${CMAKE_CURRENT_SOURCE_DIR}/control/wavelet_bank.cpp
    ${CMAKE_CURRENT_SOURCE_DIR}/sim/batch.cpp)
# -Wno-psabi: GCC notes that 32-byte vector arguments change the ABI without
# AVX; the kernels' vector helpers are inline and never cross a library boundary.
set_source_files_properties(${BIPED_VECTOR_KERNELS} PROPERTIES COMPILE_OPTIONS "-fno-trapping-math;-ffp-contract=off;-Wno-psabi")
if(BIPED_PCH)
  set_source_files_properties(${BIPED_VECTOR_KERNELS} PROPERTIES SKIP_PRECOMPILE_HEADERS ON)
endif()
