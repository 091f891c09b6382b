#!/usr/bin/env bash
# The whole test suite from scratch: installs what is missing, builds, runs every tier.
#   1. unit tests again under AddressSanitizer + UndefinedBehaviorSanitizer (build-asan/)
#   2. everything (unit, scenario, recordings, integration, smoke benchmarks) in build/, but the
#      fleet tier (label fleet: three services in network namespaces), which is run apart with
#      `ctest --test-dir build -L fleet` (docs/scaling.md: its flake, readings lost to full UDP
#      buffers and resent only at a 3 s heartbeat, is fixed, 20 of 20 runs; beside parallel builds
#      at a load of 7-9 it still failed 1 run in 6, so it stays out of the CI run)
#   3. the fuzz targets, 60 s each with seed 1 (tests/fuzz/run.sh, clang, build-fuzz/;
#      docs/fuzzing.md), skipped, saying so, when clang's fuzzer runtime is missing. The seed
#      makes the inputs tried the same on every machine: what fails here fails on a developer's
#      machine too, and a longer run there with the same seed has tried them all first.
# Recording tests look for ../shared/data and skip, saying so, when it is absent.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root"
jobs="$(nproc)"
"$root/scripts/setup.sh"

echo "== sanitizer build (unit tier) =="
cmake -S . -B build-asan -G Ninja -DCMAKE_BUILD_TYPE=Debug -DIMUPOS_SANITIZE=ON \
  -DIMUPOS_BUILD_DDS=OFF -DIMUPOS_BUILD_BENCH=OFF >/dev/null
cmake --build build-asan -j "$jobs"
ctest --test-dir build-asan -L unit --output-on-failure -j "$jobs"

echo "== full build (all tiers) =="
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo >/dev/null
cmake --build build -j "$jobs"
ctest --test-dir build --output-on-failure -j "$jobs" --timeout 600 -LE fleet

echo "== fuzzing (libFuzzer, 60 s a target, seed 1) =="
fuzz_rc=0
IMUPOS_FUZZ_SEED=1 "$root/tests/fuzz/run.sh" 60 || fuzz_rc=$?
if [ "$fuzz_rc" -eq 77 ]; then
  echo "fuzz: skipped: clang's fuzzer runtime is missing (see above)"
elif [ "$fuzz_rc" -ne 0 ]; then
  exit "$fuzz_rc"
fi
