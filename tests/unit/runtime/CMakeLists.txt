# The service runtime's pure parts: the hand-over queue, the output policy, the per-device
# bookkeeping (DeviceTracker, DeviceRegistry), the log and the health files. No DDS traffic (label unit). Built when
# IMUPOS_BUILD_DDS is on.
add_executable(imupos_runtime_unit_tests log_test.cpp
  device_registry_test.cpp
  device_tracker_test.cpp
  sample_queue_test.cpp
  state_store_test.cpp
  health_test.cpp
  worker_timing_test.cpp
  fleet_test.cpp
  writer_bindings_test.cpp)
target_link_libraries(imupos_runtime_unit_tests PRIVATE imupos::runtime GTest::gtest
                      GTest::gtest_main imupos::build_flags)
# The worker's private parts (health files, latency counts) are tested from the runtime's src/.
target_include_directories(imupos_runtime_unit_tests PRIVATE ${PROJECT_SOURCE_DIR}/service/runtime/src)
gtest_discover_tests(imupos_runtime_unit_tests PROPERTIES LABELS unit)
