# The test tiers, one folder each (modules below them), labelled for ctest -L:
#   unit         one component at a time, in one process, on inputs with known answers; reads
#                only files of the repository (label unit; tests/unit/<module>)
#   scenario     the estimator on simulated moves with exact truth (label scenario)
#   recordings   the estimator on the real recordings of ../shared/data, skipped when absent
#                (label recordings)
#   integration  imupos-service and test programs as separate processes over real DDS
#                (label integration)
#   clients      the demo, the listener and the example client through real DDS (label
#                integration)
#   docker       the image, the compose file and its topology without a Docker engine (label
#                docker)
#   fleet        three services in three network namespaces sharing the devices (root and
#                ip netns; skipped without them; label fleet, docs/scaling.md; not in
#                scripts/test.sh's run: run apart with ctest -L fleet)
#   fuzz         libFuzzer targets (IMUPOS_FUZZ, clang only; tests/fuzz/run.sh, docs/fuzzing.md):
#                their seeds and saved regressions replayed (label fuzz)
# tests/support is shared by the DDS tiers and bench/ (DDS profile, domains, child processes,
# the loopback guard).
find_package(GTest REQUIRED)
include(GoogleTest)
add_subdirectory(support)
add_subdirectory(unit)
add_subdirectory(scenario)
add_subdirectory(recordings)
add_subdirectory(offline)
if(IMUPOS_BUILD_DDS)
  add_subdirectory(integration)
  add_subdirectory(clients)
  add_subdirectory(docker)
  add_subdirectory(fleet)
endif()
if(IMUPOS_FUZZ)
  add_subdirectory(fuzz)
endif()
