# Unit tier: the core's components and the estimator on analytic inputs. No DDS, no files.
add_executable(imupos_unit_tests
  sample_gate_test.cpp
  stillness_test.cpp
  bias_test.cpp
  attitude_test.cpp
  estimator_test.cpp
  csv_test.cpp
  loopback_guard_test.cpp)
target_link_libraries(imupos_unit_tests PRIVATE imupos::core imupos::io imupos_test_support
                                                GTest::gtest_main imupos::build_flags)
gtest_discover_tests(imupos_unit_tests PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)
if(IMUPOS_BUILD_DDS AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/dds/CMakeLists.txt)
  add_subdirectory(dds)
endif()
