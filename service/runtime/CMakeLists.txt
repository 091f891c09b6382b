# imupos::runtime — the service runtime over imupos::dds: the Service (its DDS entities, listeners
# and worker thread), the hand-over queue, the per-device bookkeeping, the output policy and the
# service's logging. Only imupos-service and what exercises its parts (tests, the bench relay)
# link it; clients link imupos::dds alone.
find_package(Threads REQUIRED)
# The metrics endpoint (metrics.enabled): Debian's prometheus-cpp-dev, core and pull (HTTP).
find_package(prometheus-cpp CONFIG REQUIRED)

add_library(imupos_runtime
  src/device_registry.cpp
  src/device_tracker.cpp
  src/fleet.cpp
  src/fleet_membership.cpp
  src/health.cpp
  src/listeners.cpp
  src/log.cpp
  src/metrics.cpp
  src/output_policy.cpp
  src/sample_queue.cpp
  src/service.cpp
  src/state_saver.cpp
  src/state_store.cpp
  src/worker.cpp
  src/writer_bindings.cpp)
add_library(imupos::runtime ALIAS imupos_runtime)
target_include_directories(imupos_runtime PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(imupos_runtime
  PUBLIC imupos::dds imupos::core imupos::config
  PRIVATE imupos::build_flags Threads::Threads prometheus-cpp::pull)
