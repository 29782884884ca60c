#!/usr/bin/env bash
# Set up a fresh Debian 12 machine, build msp and run the whole test suite:
#  1. Release, static libraries, warnings as errors: every test and example (ctest);
#  2. the installed package: `cmake --install`, then examples/ built on its own against it with
#     find_package(msp COMPONENTS ...), every installed header compiled alone, the examples run;
#  3. shared libraries under AddressSanitizer + UndefinedBehaviorSanitizer: every test again.
set -euo pipefail
cd "$(dirname "$0")/.."
jobs="$(nproc)"

scripts/install-deps.sh
# The Khronos glTF-Validator for the glTF tests (npm, outside the source tree); prints its prefix.
gltf_validator_dir="$(scripts/install-gltf-validator.sh)"
# ccache, where the machine has it, makes a rebuild of unchanged files free (scripts/install-deps.sh does not install it).
launcher=()
if command -v ccache > /dev/null; then launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache); fi

cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DMSP_STRICT_WARNINGS=ON -DMSP_GLTF_VALIDATOR_DIR="$gltf_validator_dir" \
  "${launcher[@]}"
cmake --build build -j"$jobs"
ctest --test-dir build --output-on-failure -j"$jobs"

rm -rf build/stage build/consumer build/consumer-atlas
cmake --install build --prefix build/stage
cmake -S examples -B build/consumer -DCMAKE_BUILD_TYPE=Release -DCMAKE_PREFIX_PATH="$PWD/build/stage" "${launcher[@]}"
cmake --build build/consumer -j"$jobs"
ctest --test-dir build/consumer --output-on-failure -j"$jobs"
# The atlas component alone needs Eigen (+ CHOLMOD): the other components' packages are hidden.
cmake -S examples/flat_torus -B build/consumer-atlas -DCMAKE_BUILD_TYPE=Release -DCMAKE_PREFIX_PATH="$PWD/build/stage" \
  -DCMAKE_DISABLE_FIND_PACKAGE_Ceres=ON -DCMAKE_DISABLE_FIND_PACKAGE_OpenMesh=ON -DCMAKE_DISABLE_FIND_PACKAGE_OpenSubdiv=ON \
  -DCMAKE_DISABLE_FIND_PACKAGE_OpenCASCADE=ON -DCMAKE_DISABLE_FIND_PACKAGE_TinyGLTF=ON "${launcher[@]}"
cmake --build build/consumer-atlas -j"$jobs"
ctest --test-dir build/consumer-atlas --output-on-failure

cmake -S . -B build-asan -DCMAKE_BUILD_TYPE=RelWithDebInfo -DMSP_SANITIZE=ON -DMSP_BUILD_BENCH=OFF \
  -DBUILD_SHARED_LIBS=ON -DMSP_GLTF_VALIDATOR_DIR="$gltf_validator_dir" "${launcher[@]}"
cmake --build build-asan -j"$jobs"
# OpenCASCADE's static registries outlive main(): scripts/lsan-suppressions.txt names its libraries.
ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
  LSAN_OPTIONS="suppressions=$PWD/scripts/lsan-suppressions.txt:print_suppressions=0" \
  ctest --test-dir build-asan --output-on-failure -j"$jobs"
