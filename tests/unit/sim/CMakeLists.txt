# Tests of imupos::sim: the simulator's truth must be exact and its sensors true to their
# datasheets before any scenario test can trust it.
add_executable(imupos_sim_tests
  det_math_test.cpp
  rng_test.cpp
  trajectory_test.cpp
  scenario_test.cpp
  imu_simulator_test.cpp
  tool_test.cpp)
target_link_libraries(imupos_sim_tests PRIVATE imupos::sim imupos::csv GTest::gtest_main
                                               imupos::build_flags)
# The tool test runs the real executable, found through CMake rather than the working directory.
add_dependencies(imupos_sim_tests imupos-sim)
target_compile_definitions(imupos_sim_tests PRIVATE IMUPOS_SIM_TOOL="$<TARGET_FILE:imupos-sim>")
# Prefixed so that names stay unique beside the other folders' suites.
gtest_discover_tests(imupos_sim_tests TEST_PREFIX "sim." PROPERTIES LABELS unit)
