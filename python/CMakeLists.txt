# The Python package (docs/PYTHON.md): the extension biped._biped over biped_lib
# (pybind11), built into ${CMAKE_BINARY_DIR}/python/biped beside a copy of the
# pure-Python files, so `PYTHONPATH=build/<preset>/python` imports the build
# tree's package; setup.py installs the same two parts.
# The interpreter: Debian's /usr/bin/python3 (the one with python3-numpy) unless
# -DPython_EXECUTABLE says otherwise; a python3 earlier on PATH may lack numpy.
if(NOT Python_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python_EXECUTABLE /usr/bin/python3)
endif()
set(PYBIND11_FINDPYTHON ON)
find_package(Python 3.9 COMPONENTS Interpreter Development.Module REQUIRED)
find_package(pybind11 2.6 CONFIG)
if(NOT pybind11_FOUND)
  message(FATAL_ERROR "BIPED_PYTHON needs pybind11 (Debian: pybind11-dev python3-dev; scripts/install-deps.sh), "
                      "or configure with -DBIPED_PYTHON=OFF")
endif()

# The extension links the library's static modules into a shared object: they
# are compiled position-independent (the CLI and tests link the same objects;
# -fno-semantic-interposition keeps the calls inside the library as direct as
# in a non-PIC build).
get_target_property(BIPED_MODULE_TARGETS biped_lib INTERFACE_LINK_LIBRARIES)
foreach(t IN LISTS BIPED_MODULE_TARGETS)
  get_target_property(type ${t} TYPE)
  if(type STREQUAL "STATIC_LIBRARY")
    set_target_properties(${t} PROPERTIES POSITION_INDEPENDENT_CODE ON)
    if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
      target_compile_options(${t} PRIVATE -fno-semantic-interposition)
    endif()
  endif()
endforeach()

# No link-time optimisation (pybind11's default): the library is not built for it,
# and an LTO link of the extension costs more than it gains.
set(CMAKE_INTERPROCEDURAL_OPTIMIZATION OFF)
set(BIPED_PYTHON_DIR ${CMAKE_BINARY_DIR}/python/biped)
file(GLOB BIPED_BINDING_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
pybind11_add_module(_biped ${BIPED_BINDING_SOURCES})
target_link_libraries(_biped PRIVATE biped_lib)
target_compile_definitions(_biped PRIVATE BIPED_PY_VERSION="${PROJECT_VERSION}")
# The bindings are glue (the hot loop is the library's, at -O3): -O1 halves their
# compile time, and a Python controller's call costs the same (docs/PYTHON.md, Costs).
target_compile_options(_biped PRIVATE -O1)
set_target_properties(_biped PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${BIPED_PYTHON_DIR})
# The pure-Python files next to the extension (copied at every build: an edit shows at once).
file(GLOB BIPED_PY_FILES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/biped/*.py ${CMAKE_CURRENT_SOURCE_DIR}/biped/*.pyi
     ${CMAKE_CURRENT_SOURCE_DIR}/biped/py.typed)
add_custom_target(biped_python_files ALL
  COMMAND ${CMAKE_COMMAND} -E make_directory ${BIPED_PYTHON_DIR}
  COMMAND ${CMAKE_COMMAND} -E copy_if_different ${BIPED_PY_FILES} ${BIPED_PYTHON_DIR}
  DEPENDS ${BIPED_PY_FILES} COMMENT "biped Python package files")
add_dependencies(_biped biped_python_files)
if(BIPED_PCH)  # pybind11's headers are most of each binding file's compile time
  target_precompile_headers(_biped PRIVATE <pybind11/pybind11.h> <pybind11/numpy.h> <pybind11/stl.h> <Eigen/Dense>
                            <fmt/format.h> <nlohmann/json.hpp> <yaml-cpp/yaml.h> <string> <vector>)
endif()

if(BIPED_BUILD_TESTS)
  # One ctest test per pytest file (they run in parallel), on the build tree's package.
  file(GLOB BIPED_PYTESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/tests/test_*.py)
  foreach(t IN LISTS BIPED_PYTESTS)
    get_filename_component(name ${t} NAME_WE)
    add_test(NAME python.${name} COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider ${t}
             WORKING_DIRECTORY ${CMAKE_BINARY_DIR}/python)  # its biped/ is the built package
    set_tests_properties(python.${name} PROPERTIES LABELS python ENVIRONMENT
      "PYTHONPATH=${CMAKE_BINARY_DIR}/python;BIPED_CLI=$<TARGET_FILE:biped>;BIPED_SOURCE_DIR=${PROJECT_SOURCE_DIR};MPLBACKEND=Agg;PYTHONDONTWRITEBYTECODE=1")
  endforeach()
endif()
