# Unit tests of imupos::eval: the accuracy metrics, the naive baseline and the plots on synthetic
# inputs with known answers.
add_executable(imupos_eval_tests metrics_test.cpp naive_test.cpp)
target_link_libraries(imupos_eval_tests PRIVATE imupos::eval imupos::sim GTest::gtest_main
                                                imupos::build_flags)
gtest_discover_tests(imupos_eval_tests PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)
