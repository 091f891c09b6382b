# libFuzzer targets (IMUPOS_FUZZ, clang only; docs/fuzzing.md). The top-level CMakeLists.txt
# instruments every target of a fuzz build (coverage, ASan, UBSan); the targets below add
# libFuzzer's main. tests/fuzz/run.sh builds them and fuzzes each for a given time; ctest -L fuzz
# only replays their seeds and the saved regressions (tests/fuzz/regressions/<target>/), each
# input once.
#   imupos_fuzz_csv     the CSV readers (offline/csv): ReadImuCsv, ReadTrajCsv
#   imupos_fuzz_config  the configuration loader (service/config): LoadString, ToYaml round trip
#   imupos_fuzz_idl     a received imupos/imu or imupos/imu_batch message: Fast CDR into the
#                       generated types, dds::ToCore, the runtime's checks (with IMUPOS_BUILD_DDS)
include(CheckCXXSourceCompiles)
set(CMAKE_REQUIRED_LINK_OPTIONS -fsanitize=fuzzer)
check_cxx_source_compiles([[
#include <cstddef>
#include <cstdint>
extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t*, std::size_t) { return 0; }
]] IMUPOS_HAVE_LIBFUZZER)
unset(CMAKE_REQUIRED_LINK_OPTIONS)
if(NOT IMUPOS_HAVE_LIBFUZZER)
  message(FATAL_ERROR "IMUPOS_FUZZ: ${CMAKE_CXX_COMPILER} cannot link -fsanitize=fuzzer: install "
                      "clang's runtime (libclang-rt-14-dev; scripts/setup.sh)")
endif()

set(IMUPOS_FUZZ_SEEDS_DIR ${CMAKE_CURRENT_BINARY_DIR}/seeds)
# The replay's corpus directory (libFuzzer's first, written to: it stays empty), its artifacts
# and its temporary files.
set(IMUPOS_FUZZ_EMPTY_DIR ${CMAKE_CURRENT_BINARY_DIR}/replay-out)
set(IMUPOS_FUZZ_ARTIFACTS_DIR ${CMAKE_CURRENT_BINARY_DIR}/replay-artifacts)
set(IMUPOS_FUZZ_TMP_DIR ${CMAKE_CURRENT_BINARY_DIR}/replay-tmp)  # the CSV target's files
file(MAKE_DIRECTORY ${IMUPOS_FUZZ_EMPTY_DIR} ${IMUPOS_FUZZ_ARTIFACTS_DIR} ${IMUPOS_FUZZ_TMP_DIR})

# The generated seeds (IDL messages) and the configuration dictionary: fuzz_prepare OUT.
add_executable(imupos_fuzz_prepare fuzz_prepare.cpp)
target_link_libraries(imupos_fuzz_prepare PRIVATE imupos::config imupos::build_flags)
if(IMUPOS_BUILD_DDS)
  target_link_libraries(imupos_fuzz_prepare PRIVATE imupos::msgs)
  target_compile_definitions(imupos_fuzz_prepare PRIVATE IMUPOS_FUZZ_WITH_IDL=1)
endif()
add_test(NAME Fuzz.Prepare COMMAND imupos_fuzz_prepare ${IMUPOS_FUZZ_SEEDS_DIR})
set_tests_properties(Fuzz.Prepare PROPERTIES LABELS fuzz FIXTURES_SETUP imupos_fuzz_seeds)

# imupos_add_fuzzer(NAME SOURCE LIBRARIES... SEEDS dir...): the target imupos_fuzz_NAME and the
# test Fuzz.NAME.SeedsAndRegressions, which runs each seed and saved regression once.
function(imupos_add_fuzzer name source)
  cmake_parse_arguments(PARSE_ARGV 2 arg "" "" "LIBRARIES;SEEDS")
  set(target imupos_fuzz_${name})
  add_executable(${target} ${source})
  target_compile_options(${target} PRIVATE -fsanitize=fuzzer)
  target_link_options(${target} PRIVATE -fsanitize=fuzzer)
  target_link_libraries(${target} PRIVATE ${arg_LIBRARIES} imupos::build_flags)
  set(dirs ${arg_SEEDS})
  if(IS_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${name})
    list(APPEND dirs ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${name})
  endif()
  # A hang or a runaway allocation fails within seconds, as a crash does; what fails is copied
  # to replay-artifacts/ (libFuzzer prints where).
  add_test(NAME Fuzz.${name}.SeedsAndRegressions
           COMMAND ${target} -runs=0 -timeout=10 -rss_limit_mb=2048
                   -artifact_prefix=${IMUPOS_FUZZ_ARTIFACTS_DIR}/ ${IMUPOS_FUZZ_EMPTY_DIR} ${dirs})
  set_tests_properties(Fuzz.${name}.SeedsAndRegressions PROPERTIES
                       LABELS fuzz FIXTURES_REQUIRED imupos_fuzz_seeds TIMEOUT 600
                       ENVIRONMENT TMPDIR=${IMUPOS_FUZZ_TMP_DIR})
endfunction()

imupos_add_fuzzer(csv csv_fuzz.cpp
                  LIBRARIES imupos::csv
                  SEEDS ${CMAKE_CURRENT_SOURCE_DIR}/corpus/csv)
# The shipped configuration and profiles are seeds as they are (config/ read recursively).
imupos_add_fuzzer(config config_fuzz.cpp
                  LIBRARIES imupos::config imupos::core
                  SEEDS ${CMAKE_CURRENT_SOURCE_DIR}/corpus/config ${PROJECT_SOURCE_DIR}/config)
if(IMUPOS_BUILD_DDS)
  imupos_add_fuzzer(idl idl_fuzz.cpp
                    LIBRARIES imupos::runtime imupos::dds imupos::config imupos::core
                    SEEDS ${IMUPOS_FUZZ_SEEDS_DIR}/idl)
else()
  message(STATUS "IMUPOS_FUZZ: imupos_fuzz_idl needs IMUPOS_BUILD_DDS (Fast DDS): not built")
endif()
