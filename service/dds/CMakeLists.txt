# imupos::dds — what every DDS client of imupos links (the service, the clients, the tests and
# benchmarks): the IDL types generated at build time (imupos::msgs), the one conversion point
# between them and imupos's own types, RAII around Fast DDS entities, topic and profile names and
# the QoS file. The service runtime is imupos::runtime (service/runtime).
find_package(fastcdr REQUIRED)
find_package(fastrtps REQUIRED)
# DDS Security's files are checked before Fast DDS reads them (src/security.cpp).
find_package(OpenSSL REQUIRED)
find_program(IMUPOS_FASTDDSGEN fastddsgen REQUIRED)

# --- Generated types: idl/imupos.idl -> <build>/generated/imupos/idl/*.{h,cxx}, never edited ---
set(imupos_idl ${IMUPOS_SOURCE_DIR}/idl/imupos.idl)
set(imupos_gen_dir ${CMAKE_CURRENT_BINARY_DIR}/generated/imupos/idl)
set(imupos_gen_sources ${imupos_gen_dir}/imupos.cxx ${imupos_gen_dir}/imuposPubSubTypes.cxx)
set(imupos_gen_headers ${imupos_gen_dir}/imupos.h ${imupos_gen_dir}/imuposPubSubTypes.h)
add_custom_command(
  OUTPUT ${imupos_gen_sources} ${imupos_gen_headers}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${imupos_gen_dir}
  COMMAND ${IMUPOS_FASTDDSGEN} -replace -d ${imupos_gen_dir} ${imupos_idl}
  DEPENDS ${imupos_idl}
  COMMENT "fastddsgen: generating the imupos topic types from idl/imupos.idl"
  VERBATIM)

# --- The ROS 2 messages imupos reads and writes: idl/ros2/ros2_msgs.idl ->
# <build>/generated/imupos/ros2/*.{h,cxx}. -typeros2 gives the DDS type names ROS 2 uses
# (sensor_msgs::msg::dds_::Imu_); -cs because ROS's field names differ from their types' names in
# case only (geometry_msgs::msg::Pose pose), which IDL's case-insensitive rule refuses. ---
set(imupos_ros2_idl ${IMUPOS_SOURCE_DIR}/idl/ros2/ros2_msgs.idl)
set(imupos_ros2_gen_dir ${CMAKE_CURRENT_BINARY_DIR}/generated/imupos/ros2)
set(imupos_ros2_gen_sources ${imupos_ros2_gen_dir}/ros2_msgs.cxx
    ${imupos_ros2_gen_dir}/ros2_msgsPubSubTypes.cxx)
set(imupos_ros2_gen_headers ${imupos_ros2_gen_dir}/ros2_msgs.h
    ${imupos_ros2_gen_dir}/ros2_msgsPubSubTypes.h)
add_custom_command(
  OUTPUT ${imupos_ros2_gen_sources} ${imupos_ros2_gen_headers}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${imupos_ros2_gen_dir}
  COMMAND ${IMUPOS_FASTDDSGEN} -typeros2 -cs -replace -d ${imupos_ros2_gen_dir} ${imupos_ros2_idl}
  DEPENDS ${imupos_ros2_idl}
  COMMENT "fastddsgen: generating the ROS 2 message types from idl/ros2/ros2_msgs.idl"
  VERBATIM)

# The generated code is compiled without the project's warning flags (it is not ours to fix).
add_library(imupos_msgs STATIC ${imupos_gen_sources} ${imupos_gen_headers}
            ${imupos_ros2_gen_sources} ${imupos_ros2_gen_headers})
add_library(imupos::msgs ALIAS imupos_msgs)
target_include_directories(imupos_msgs PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_BINARY_DIR}/generated>
                                              $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(imupos_msgs PUBLIC fastcdr fastrtps)
# Position-independent so that a client may link it into a shared library of its own.
set_target_properties(imupos_msgs PROPERTIES POSITION_INDEPENDENT_CODE ON EXPORT_NAME msgs)

# --- The SDK (docs/usage.md, "Building a client against the installed SDK") ---
# cmake --install gives a client project the IDL (share/imupos/idl), the types library and its
# headers (lib/libimupos_msgs.a, include/imupos/idl/) and the package imupos
# (lib/cmake/imupos: find_package(imupos) -> imupos::msgs, imupos_IDL_DIR, imupos_QOS_FILE).
# Static: nothing to find at run time, and no ABI of ours to keep; Fast DDS stays shared. All of it
# is the install component sdk (cmake --install BUILD --component sdk: the SDK alone), with the QoS
# profiles the clients load (also installed, with the rest of config/, by the top CMakeLists.txt).
include(CMakePackageConfigHelpers)
set(IMUPOS_INSTALL_IDL_DIR "${CMAKE_INSTALL_DATADIR}/imupos/idl")
set(IMUPOS_INSTALL_CMAKE_DIR "${CMAKE_INSTALL_LIBDIR}/cmake/imupos")
install(FILES ${imupos_idl} DESTINATION ${IMUPOS_INSTALL_IDL_DIR} COMPONENT sdk)
install(FILES ${imupos_gen_headers} DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/imupos/idl COMPONENT sdk)
install(FILES ${IMUPOS_SOURCE_DIR}/config/imupos_qos.xml DESTINATION ${IMUPOS_INSTALL_CONFIG_DIR}
        COMPONENT sdk)
install(TARGETS imupos_msgs EXPORT imupos-targets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT sdk)
install(EXPORT imupos-targets NAMESPACE imupos:: DESTINATION ${IMUPOS_INSTALL_CMAKE_DIR}
        COMPONENT sdk)
configure_package_config_file(
  ${IMUPOS_SOURCE_DIR}/cmake/imupos-config.cmake.in ${CMAKE_CURRENT_BINARY_DIR}/imupos-config.cmake
  INSTALL_DESTINATION ${IMUPOS_INSTALL_CMAKE_DIR}
  PATH_VARS IMUPOS_INSTALL_IDL_DIR IMUPOS_INSTALL_CONFIG_DIR)
# 0.x: a new minor version may change the types, so only the same major.minor is compatible.
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/imupos-config-version.cmake
                                 VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/imupos-config.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/imupos-config-version.cmake
        DESTINATION ${IMUPOS_INSTALL_CMAKE_DIR} COMPONENT sdk)

# Where the shipped QoS profile is found when the configuration names none: the source tree
# (build-tree runs and tests), then the installed copy.
add_library(imupos_dds
  src/convert.cpp
  src/ros2_convert.cpp
  src/participant.cpp
  src/shm_clean.cpp
  src/guarded_type.cpp
  src/security.cpp
  src/interfaces.cpp
  src/fleet.cpp
  src/partitions.cpp)
add_library(imupos::dds ALIAS imupos_dds)
target_include_directories(imupos_dds PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(imupos_dds
  PUBLIC imupos::msgs imupos::core
  PRIVATE OpenSSL::Crypto imupos::build_flags)
target_compile_definitions(imupos_dds PRIVATE
  IMUPOS_QOS_FILE_SOURCE="${IMUPOS_SOURCE_DIR}/config/imupos_qos.xml"
  IMUPOS_QOS_FILE_INSTALLED="${CMAKE_INSTALL_FULL_DATADIR}/imupos/config/imupos_qos.xml")

