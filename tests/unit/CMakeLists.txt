# Unit tier: one component at a time, in one process, on inputs with known answers. No DDS
# traffic and no network; the only files read are the repository's own (the shipped
# configuration and QoS file) and files a test writes into its own temporary directory. One
# folder per module.
#   core     the estimator's parts and DeviceEstimator on analytic inputs
#   cli      the programs' shared main (RunProgram) and its command line on CLI11
#   csv      the CSV readers and writers
#   config   the key table, loading, writing, the shipped config/imupos.yaml and profiles
#   sim      the simulator's exact truth and datasheet sensors (and the imupos-sim tool)
#   eval     the metrics, the naive baseline and the plots
#   replay   imupos-replay on malformed input
#   support  the test support's own readers (the loopback guard's /proc parsers)
#   dds      the one IDL <-> imupos conversion point and the QoS file (with IMUPOS_BUILD_DDS)
#   runtime  the service runtime's queue, output policy and per-device bookkeeping (with
#            IMUPOS_BUILD_DDS)
#   bridge   imupos-bridge's line parser, units, line reader and OSC decoding (with
#            IMUPOS_BUILD_DDS, as the clients)
#   status   imupos-status's table and JSON of a status (with IMUPOS_BUILD_DDS)
add_executable(imupos_unit_tests
  core/ring_buffer_test.cpp
  core/sample_gate_test.cpp
  core/rest_detector_test.cpp
  core/force_gates_test.cpp
  core/sorted_blocks_test.cpp
  core/rest_window_test.cpp
  core/attitude_test.cpp
  core/rest_estimates_test.cpp
  core/levelling_test.cpp
  core/gyro_calibration_test.cpp
  core/drift_covariance_test.cpp
  core/mount_test.cpp
  core/commands_test.cpp
  core/strapdown_test.cpp
  core/published_tilt_test.cpp
  core/velocity_dedrift_test.cpp
  core/estimator_test.cpp
  cli/program_test.cpp
  cli/command_line_test.cpp
  cli/interface_addresses_test.cpp
  csv/csv_test.cpp
  support/loopback_guard_test.cpp)
target_include_directories(imupos_unit_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/core)
target_link_libraries(imupos_unit_tests PRIVATE imupos::core imupos::csv imupos::cli
                                                imupos_test_support GTest::gtest_main
                                                imupos::build_flags)
gtest_discover_tests(imupos_unit_tests PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)

add_subdirectory(config)
add_subdirectory(sim)
add_subdirectory(eval)
add_subdirectory(replay)
add_subdirectory(cli)
if(IMUPOS_BUILD_DDS)
  add_subdirectory(dds)
  add_subdirectory(runtime)
  add_subdirectory(bridge)
  add_subdirectory(status)
endif()

# docs/architecture.md holds: its rooms exist and include only what they may.
add_test(NAME Architecture.EachRoomIncludesOnlyWhatItMay
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/support/architecture_test.sh ${PROJECT_SOURCE_DIR})
set_tests_properties(Architecture.EachRoomIncludesOnlyWhatItMay PROPERTIES LABELS unit)
