cmake_minimum_required(VERSION 3.22)
project(imupos VERSION 0.1.0 LANGUAGES CXX)

# Project-prefixed options; no global flags beyond the language standard.
option(IMUPOS_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(IMUPOS_WERROR "Treat warnings as errors" OFF)
option(IMUPOS_BUILD_DDS "Build the DDS service, IDL types and clients (needs Fast DDS)" ON)
option(IMUPOS_BUILD_TESTS "Build the tests" ON)
option(IMUPOS_BUILD_BENCH "Build the benchmarks (needs Google Benchmark)" ON)
option(IMUPOS_FUZZ "Build the libFuzzer targets of tests/fuzz (clang; docs/fuzzing.md)" OFF)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

# Warnings and sanitizers are attached to targets through this interface library.
add_library(imupos_build_flags INTERFACE)
add_library(imupos::build_flags ALIAS imupos_build_flags)
target_compile_options(imupos_build_flags INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
                                                    -Wno-sign-conversion)
if(IMUPOS_WERROR)
  target_compile_options(imupos_build_flags INTERFACE -Werror)
endif()
if(IMUPOS_SANITIZE)
  target_compile_options(imupos_build_flags INTERFACE -fsanitize=address,undefined
                                                      -fno-omit-frame-pointer -fno-sanitize-recover=all)
  target_link_options(imupos_build_flags INTERFACE -fsanitize=address,undefined)
endif()
# A fuzz build instruments every target it compiles, the generated IDL types included: coverage
# for libFuzzer, ASan and UBSan (fatal), and assertions on whatever the build type says.
if(IMUPOS_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "IMUPOS_FUZZ needs clang (CXX=clang++): libFuzzer is clang's")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer
                      -fno-sanitize-recover=all -UNDEBUG)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)

# Where tools and tests find shipped files: from CMake definitions, never from the working directory.
set(IMUPOS_SOURCE_DIR ${PROJECT_SOURCE_DIR})
set(IMUPOS_SHARED_DATA_DIR "${PROJECT_SOURCE_DIR}/../shared/data" CACHE PATH
    "Real recordings used by the recording tests (skipped when absent)")

include(GNUInstallDirs)
set(IMUPOS_INSTALL_CONFIG_DIR "${CMAKE_INSTALL_DATADIR}/imupos/config")

# The rooms (docs/architecture.md): service/ (core, config, cli, dds, runtime, app), offline/ (csv, sim,
# eval, replay), clients/, then the tests and the benchmarks.
add_subdirectory(service)
add_subdirectory(offline)
if(IMUPOS_BUILD_DDS)
  add_subdirectory(clients)
endif()
if(IMUPOS_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(IMUPOS_BUILD_BENCH)
  add_subdirectory(bench)
endif()

install(DIRECTORY config/ DESTINATION ${IMUPOS_INSTALL_CONFIG_DIR})
