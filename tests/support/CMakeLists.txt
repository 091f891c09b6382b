# Test support shared by the DDS tiers (tests/integration, tests/clients, tests/docker) and the
# benchmarks: child processes that cannot outlive them (child_process), the DDS profile and domain
# of a test (dds_test_env), and the loopback guard.
#
# The guard: while the DDS tiers run, imupos-loopback-guard watches every imupos process (and the
# discovery server) and fails the run, naming the process and the address, if one binds a UDP
# socket off loopback or a multicast group is joined on another interface. guard.start and
# guard.report are the setup and cleanup of the CTest fixture loopback_guard, which every test of
# a DDS tier requires (imupos_guard_dds_tests), so any selection of them is watched too.
add_library(imupos_test_support STATIC child_process.cpp dds_test_env.cpp loopback_guard.cpp)
target_include_directories(imupos_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(imupos_test_support PRIVATE imupos::build_flags)

add_executable(imupos-loopback-guard loopback_guard_main.cpp)
target_link_libraries(imupos-loopback-guard PRIVATE imupos_test_support imupos::build_flags)

if(IMUPOS_BUILD_DDS)
  set(guard_state ${CMAKE_CURRENT_BINARY_DIR}/loopback_guard)
  add_test(NAME guard.start
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/guard_start.sh
                   $<TARGET_FILE:imupos-loopback-guard> ${guard_state})
  add_test(NAME guard.report
           COMMAND $<TARGET_FILE:imupos-loopback-guard> report --state ${guard_state})
  set_tests_properties(guard.start PROPERTIES FIXTURES_SETUP loopback_guard LABELS guard
                       TIMEOUT 30)
  set_tests_properties(guard.report PROPERTIES FIXTURES_CLEANUP loopback_guard LABELS guard
                       TIMEOUT 30)
endif()

# Called at the end of each DDS tier's CMakeLists.txt: every test defined there so far requires
# the loopback guard's fixture.
function(imupos_guard_dds_tests)
  if(NOT IMUPOS_BUILD_DDS)
    return()
  endif()
  get_property(dds_tests DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR} PROPERTY TESTS)
  foreach(t ${dds_tests})
    set_property(TEST ${t} APPEND PROPERTY FIXTURES_REQUIRED loopback_guard)
  endforeach()
endfunction()
