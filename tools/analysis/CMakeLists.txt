# The analysis program behind docs/RESULTS.md: `biped_analysis` regenerates
# every number in that file (run it without arguments).
add_executable(biped_analysis biped_analysis.cpp)
target_link_libraries(biped_analysis PRIVATE biped_lib fmt::fmt)


# The measurement that chose sim.integrator's adaptive method (docs/PERFORMANCE.md,
# "The adaptive integrator"): SUNDIALS CVODE and ARKODE against Boost.Odeint's
# dopri5 on the closed loop. Boost's headers come with libpagmo-dev.
find_package(Boost REQUIRED)
add_executable(integrator_choice integrator_choice.cpp)
target_link_libraries(integrator_choice PRIVATE biped_lib Boost::headers SUNDIALS::cvode_shared
                      SUNDIALS::arkode_shared SUNDIALS::nvecserial_shared SUNDIALS::sunlinsoldense_shared
                      SUNDIALS::sunmatrixdense_shared SUNDIALS::sunnonlinsolfixedpoint_shared)

# docs/RESULTS.md §2f's Phi = 1e-4 row with error control: RK4 at four steps
# against cvode_bdf at three tolerances, one run of one binary.
add_executable(phi_h_adaptive phi_h_adaptive.cpp)
target_link_libraries(phi_h_adaptive PRIVATE biped_lib)
