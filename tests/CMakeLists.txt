# Tiers: unit (no DDS), config, sim/scenario (simulated truth), recordings (../shared/data),
# integration (real DDS between processes). Each folder registers its own tests and labels.
find_package(GTest REQUIRED)
include(GoogleTest)
# Shared by the DDS tiers and bench/: the test DDS profile and domains, the loopback guard.
add_subdirectory(support)
foreach(dir unit config sim scenario recordings eval integration clients docker)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    if(dir STREQUAL "integration" OR dir STREQUAL "clients" OR dir STREQUAL "docker")
      if(NOT IMUPOS_BUILD_DDS)
        continue()
      endif()
    endif()
    add_subdirectory(${dir})
  endif()
endforeach()
