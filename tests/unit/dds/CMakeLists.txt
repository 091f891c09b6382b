# The DDS client library: the one IDL <-> imupos conversion point (round trips through the
# conversion and through CDR) and the shipped QoS file. No DDS traffic (label unit). Built when
# IMUPOS_BUILD_DDS is on.
add_executable(imupos_dds_unit_tests convert_test.cpp ros2_convert_test.cpp qos_profiles_test.cpp
                                     shm_clean_test.cpp
                                     guarded_type_test.cpp security_test.cpp interfaces_test.cpp
                                     partitions_test.cpp)
target_link_libraries(imupos_dds_unit_tests PRIVATE imupos::dds GTest::gtest GTest::gtest_main
                      imupos::build_flags)
target_compile_definitions(imupos_dds_unit_tests PRIVATE IMUPOS_SOURCE_DIR="${IMUPOS_SOURCE_DIR}")
gtest_discover_tests(imupos_dds_unit_tests PROPERTIES LABELS unit)
