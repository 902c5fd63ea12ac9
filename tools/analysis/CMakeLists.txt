# The analysis program behind docs/RESULTS.md: `biped_analysis` regenerates
# every number in that file (run it without arguments).
add_executable(biped_analysis biped_analysis.cpp)
target_link_libraries(biped_analysis PRIVATE biped_lib fmt::fmt)
