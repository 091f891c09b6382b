# Topic-level integration tests (label integration): imupos-service as its own process, the test
# publishers (imupos-itest-pub) in others, the driver subscribing in its own. Each test draws its
# own free DDS domain in [20, 230] (none of this host's participants on it), so that concurrent
# runs (other build trees, CI) and other suites on domain 0 never meet; set the environment
# variable IMUPOS_ITEST_DOMAIN_BASE to use base + a fixed offset per test instead.

add_library(imupos_itest_common STATIC itest_common.cpp)
target_include_directories(imupos_itest_common PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
# The expected outputs run the service's OutputPolicy (imupos::runtime); the test programs
# themselves are DDS clients (imupos::dds).
target_link_libraries(imupos_itest_common PUBLIC imupos::dds imupos::sim imupos::config imupos::cli
                      imupos_test_support PRIVATE imupos::runtime imupos::build_flags)

add_executable(imupos-itest-pub itest_pub_main.cpp)
target_link_libraries(imupos-itest-pub PRIVATE imupos_itest_common imupos::build_flags)

# A ROS 2 IMU driver's sensor_msgs/Imu writer, as plain Fast DDS (no ROS 2 on Debian 12).
add_executable(imupos-itest-ros2-pub itest_ros2_pub_main.cpp)
target_link_libraries(imupos-itest-ros2-pub PRIVATE imupos_itest_common imupos::build_flags)

add_executable(imupos-latency latency_main.cpp)
target_link_libraries(imupos-latency PRIVATE imupos_itest_common imupos::build_flags)

# LD_PRELOAD probe counting the service worker's allocations (see alloc_probe.cpp).
add_library(imupos_alloc_probe SHARED alloc_probe.cpp)
target_link_libraries(imupos_alloc_probe PRIVATE imupos::build_flags)

add_executable(imupos_integration_tests integration_test.cpp security_test.cpp)
target_link_libraries(imupos_integration_tests PRIVATE imupos_itest_common imupos::csv
                      imupos::runtime GTest::gtest
                      GTest::gtest_main imupos::build_flags)
target_compile_definitions(imupos_integration_tests PRIVATE
  IMUPOS_SERVICE_EXE="$<TARGET_FILE:imupos-service>"
  IMUPOS_ITEST_PUB_EXE="$<TARGET_FILE:imupos-itest-pub>"
  IMUPOS_ITEST_ROS2_PUB_EXE="$<TARGET_FILE:imupos-itest-ros2-pub>"
  IMUPOS_LATENCY_EXE="$<TARGET_FILE:imupos-latency>"
  IMUPOS_COMMAND_EXE="$<TARGET_FILE:imupos-command>"
  IMUPOS_HEADSET_EXE="$<TARGET_FILE:imupos-headset>"
  IMUPOS_LISTEN_EXE="$<TARGET_FILE:imupos-listen>"
  IMUPOS_ALLOC_PROBE_LIB="$<TARGET_FILE:imupos_alloc_probe>"
  IMUPOS_ITEST_WORK_DIR="${CMAKE_CURRENT_BINARY_DIR}/work"
  IMUPOS_SOURCE_DIR="${IMUPOS_SOURCE_DIR}")
if(TARGET imupos-replay)
  target_compile_definitions(imupos_integration_tests PRIVATE
    IMUPOS_REPLAY_EXE="$<TARGET_FILE:imupos-replay>")
  add_dependencies(imupos_integration_tests imupos-replay)
endif()
add_dependencies(imupos_integration_tests imupos-service imupos-itest-pub imupos-itest-ros2-pub
                 imupos-latency imupos-command imupos-headset imupos-listen
                 imupos_alloc_probe)

# One ctest test per gtest test NAME of the integration binary EXE, run alone (they share the
# machine's DDS ports and shared memory): imupos_integration_tests_of(EXE NAME...).
function(imupos_integration_tests_of exe)
  foreach(name ${ARGN})
    add_test(NAME integration.${name} COMMAND ${exe} --gtest_filter=*.${name})
    set_tests_properties(integration.${name} PROPERTIES LABELS integration TIMEOUT 120
                         RESOURCE_LOCK imupos_integration)
  endforeach()
endfunction()

# One CTest test per case, so each reports (and times out) on its own.
imupos_integration_tests_of(imupos_integration_tests
    AnOrphanPortIsRemovedAndAPortWithItsLockLeftIsALeak
    SingleDeviceMatchesOfflineReplay
    TwentyDevicesEstimatedIndependently
    LateJoinerGetsCurrentBiasAndStillness
    AMountedBodysPoseIsPublishedAsTheEstimatorComputesIt
    PoseBatchesCarryEveryPoseOfThePoseTopicInOrder
    PoseBatchOnlyLeavesThePoseTopicSilent
    StatusTimingSplitCoversEveryReadingOnceWithEachStagesMeanP99AndMax
    BadSamplesRejectedCountedAndIsolated
    MetricsEndpointOverLoopbackHttpCountsWhatTheStatusTopicCarries
    PublisherRestartHandledAndReported
    AKilledServiceResumesItsDevicesFromTheirSavedStateAndCountsTheOutage
    MalformedMessagesAreDroppedAndCountedAndTheServiceGoesOn
    BurstAtTenTimesNominalRateReportsLosses
    ASecondWriterOnADeviceIdIsRefusedAndChangesNothing
    OneDevicesBurstIsDroppedOnThatDeviceAlone
    CommandsAreAppliedAnsweredAndShownOnTheTopics
    BadConfigurationStopsStartup
    DevicesBeyondMaximumRefusedAndSilentOnesReleased
    UdpOnlyProfileGivesTheSameOutputs
    ReadingsSteppedOnTheReceiveThreadGiveExactlyTheQueuedOutputs
    EveryDdsSocketStaysOnLoopback
    LoopbackGuardNamesTheNetworkProfilesSockets
    WorkerAllocatesNothingPerSampleOnceWarm
    KillingTheActiveServiceLeavesNoPoseGapOverTwoHundredMilliseconds
    SampleToPoseLatency
    Ros2BestEffortImuGivesOdometryAndPoseWithItsStampsFramesAndCovariance
    Ros2ReliableImuWriterMatchesTooAndImuWithoutGyroOrAccelIsRefusedAndCounted
    Ros2EnabledWithoutDevicesStopsStartup
    SecuredServiceHeadsetAndListenerExchangePoses
    AParticipantWithoutAValidIdentityMatchesNothing
    AReadOnlyPoseClientCannotPublishReadings
    ARevokedDeviceMatchesNothingOnceTheOthersHaveTheNewFiles
    ATamperedPermissionsFileStopsStartupNamingTheFile
    ADeviceIdentityWritingItsOwnIdGetsPosesAndAnotherDevicesIdIsRefusedAndCounted
    AHeadsetInAPartitionItsIdentityWasNotGrantedGetsNoWriter
    WithoutSecurityReadingsInADevicesPartitionOrInNoneAreServedAlike)

# Network exposure (docs/security.md): the service and clients restricted to one address with
# --dds-interfaces, each test in a network namespace it makes itself (skips without root). A
# binary of its own: each test moves its process into that namespace.
add_executable(imupos_network_exposure_tests network_exposure_test.cpp)
target_link_libraries(imupos_network_exposure_tests PRIVATE imupos_itest_common GTest::gtest
                      GTest::gtest_main imupos::build_flags)
target_compile_definitions(imupos_network_exposure_tests PRIVATE
  IMUPOS_SERVICE_EXE="$<TARGET_FILE:imupos-service>"
  IMUPOS_HEADSET_EXE="$<TARGET_FILE:imupos-headset>"
  IMUPOS_LISTEN_EXE="$<TARGET_FILE:imupos-listen>"
  IMUPOS_ITEST_WORK_DIR="${CMAKE_CURRENT_BINARY_DIR}/work")
add_dependencies(imupos_network_exposure_tests imupos-service imupos-headset imupos-listen)
imupos_integration_tests_of(imupos_network_exposure_tests
    RestrictedToOneAddressNothingBindsAnotherAndPosesFlowOverSharedMemory
    RestrictedToOneAddressNothingBindsAnotherAndPosesFlowOverUdp
    WithoutAListTheNetworkProfileBindsEveryInterface
    AnAddressThisHostDoesNotHaveStopsEveryProgramNamingIt)

# What Fast DDS's access control enforces about partitions (docs/security.md): secured writers
# made in this process against permissions scripts/security.sh made and signed at run time.
add_executable(imupos_partition_permissions_tests partition_permissions_test.cpp)
target_link_libraries(imupos_partition_permissions_tests PRIVATE imupos_itest_common
                      GTest::gtest GTest::gtest_main imupos::build_flags)
target_compile_definitions(imupos_partition_permissions_tests PRIVATE
  IMUPOS_ITEST_WORK_DIR="${CMAKE_CURRENT_BINARY_DIR}/work"
  IMUPOS_SOURCE_DIR="${IMUPOS_SOURCE_DIR}")
imupos_integration_tests_of(imupos_partition_permissions_tests
    ADeviceGrantedOnePartitionGetsNoWriterInAnotherOrInNone
    AnInputReaderInNoneAndDeviceStarMatchesWritersInNoneAndInADevicesOwn)

imupos_guard_dds_tests()
