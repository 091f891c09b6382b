# The fleet tier (label fleet; docs/scaling.md): three services in three network namespaces
# joined by a veth bridge, with a Fast DDS discovery server, sharing 300 simulated devices; a
# member stopped (SIGTERM) and killed (SIGKILL) and its devices taken over. Needs root and
# `ip netns`; skips (exit 77) where namespaces cannot be made. Nothing is routed off the host: the
# namespaces have no link to the host's own network.
add_executable(imupos_fleet_probe fleet_probe.cpp)
target_link_libraries(imupos_fleet_probe PRIVATE imupos::dds imupos::build_flags)

add_test(NAME fleet.ThreeNamespacesServeEachDeviceOnceAndTakeOverAStoppedMember
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/fleet_test.sh)
set_tests_properties(fleet.ThreeNamespacesServeEachDeviceOnceAndTakeOverAStoppedMember PROPERTIES
  LABELS fleet TIMEOUT 240 SKIP_RETURN_CODE 77 RESOURCE_LOCK imupos_integration
  ENVIRONMENT "BUILD_DIR=${CMAKE_BINARY_DIR};IMUPOS_SOURCE_DIR=${IMUPOS_SOURCE_DIR};WORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/work")
# The loopback guard watches it too: its processes bind off loopback, but in namespaces of their
# own with no route off the host, which the guard accepts as contained.
imupos_guard_dds_tests()
