# Google Benchmark suite: every bench/bench_*.cpp goes into one executable,
# `biped_bench` (preset "bench": Release, -DBIPED_BUILD_BENCH=ON).
find_package(benchmark REQUIRED)
file(GLOB BIPED_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench_*.cpp)
add_executable(biped_bench ${BIPED_BENCH_SOURCES})
target_link_libraries(biped_bench PRIVATE biped_lib benchmark::benchmark benchmark::benchmark_main)
target_compile_definitions(biped_bench PRIVATE BIPED_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
