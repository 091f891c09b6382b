# The service runtime's pure parts: the hand-over queue and the output policy. No DDS traffic
# (label unit). Built when IMUPOS_BUILD_DDS is on.
add_executable(imupos_runtime_unit_tests sample_queue_test.cpp)
target_link_libraries(imupos_runtime_unit_tests PRIVATE imupos::runtime GTest::gtest
                      GTest::gtest_main imupos::build_flags)
gtest_discover_tests(imupos_runtime_unit_tests PROPERTIES LABELS unit)
