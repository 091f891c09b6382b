# The service room: the pure estimator core, the configuration, the programs' command-line
# support, and (with IMUPOS_BUILD_DDS) the DDS client library, the service runtime and
# imupos-service (docs/architecture.md).
add_subdirectory(core)
add_subdirectory(config)
add_subdirectory(cli)
if(IMUPOS_BUILD_DDS)
  add_subdirectory(dds)
  add_subdirectory(runtime)
  add_subdirectory(app)
endif()
