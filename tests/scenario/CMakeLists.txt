# Scenario tier: the estimator on simulated moves with exact truth, in-process (imupos::sim ->
# imupos::core -> imupos::eval). Asserts the accuracy the report (docs/accuracy.md) shows, and a
# checksum of one fixed replay so that any change of the estimator's output is seen.
add_executable(imupos_scenario_tests accuracy_test.cpp replay_checksum_test.cpp covariance_test.cpp
                                     gyro_errors_test.cpp)
target_link_libraries(imupos_scenario_tests PRIVATE imupos::eval imupos::sim imupos::core
                                                    GTest::gtest_main imupos::build_flags)
gtest_discover_tests(imupos_scenario_tests PROPERTIES LABELS scenario DISCOVERY_TIMEOUT 60)
