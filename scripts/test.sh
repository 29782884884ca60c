#!/usr/bin/env bash
# Set up a fresh Debian 12 machine, build msp and run the whole test suite: once in Release
# with warnings as errors, once under AddressSanitizer + UndefinedBehaviorSanitizer.
set -euo pipefail
cd "$(dirname "$0")/.."
jobs="$(nproc)"

scripts/install-deps.sh
# The Khronos glTF-Validator for the glTF tests (npm, outside the source tree); prints its prefix.
gltf_validator_dir="$(scripts/install-gltf-validator.sh)"

cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DMSP_STRICT_WARNINGS=ON -DMSP_GLTF_VALIDATOR_DIR="$gltf_validator_dir"
cmake --build build -j"$jobs"
ctest --test-dir build --output-on-failure -j"$jobs"

cmake -S . -B build-asan -DCMAKE_BUILD_TYPE=RelWithDebInfo -DMSP_SANITIZE=ON -DMSP_BUILD_BENCH=OFF \
  -DMSP_GLTF_VALIDATOR_DIR="$gltf_validator_dir"
cmake --build build-asan -j"$jobs"
# OpenCASCADE's static registries outlive main(): scripts/lsan-suppressions.txt names its libraries.
ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
  LSAN_OPTIONS="suppressions=$PWD/scripts/lsan-suppressions.txt:print_suppressions=0" \
  ctest --test-dir build-asan --output-on-failure -j"$jobs"
