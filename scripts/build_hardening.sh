#!/usr/bin/env bash
# Configures the hardening tree (clang, AddressSanitizer + UndefinedBehaviorSanitizer for every
# library, test and the CLI) and builds the libFuzzer harnesses of tests/fuzz/ with the
# libraries they parse with; scripts/sanitizer_tests.sh builds the tests it runs. A folder of its
# own (ccache keeps both this tree's and the main build's objects).
#   bash scripts/build_hardening.sh [build folder, default build-asan]
# Needs scripts/install_hardening_deps.sh. Open3D (not instrumented) and the benchmarks are off.
set -euo pipefail
cd "$(dirname "$0")/.."
build="${1:-build-asan}"
linker=()
if command -v ld.lld-14 >/dev/null 2>&1 || command -v ld.lld >/dev/null 2>&1; then
  linker=(-DCMAKE_EXE_LINKER_FLAGS=-fuse-ld=lld -DCMAKE_SHARED_LINKER_FLAGS=-fuse-ld=lld)
fi
CC=clang-14 CXX=clang++-14 cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g" -DCMAKE_C_FLAGS_RELWITHDEBINFO="-O1 -g" \
  -DREEFMAP_SANITIZE=ON -DREEFMAP_FUZZ=ON -DREEFMAP_BUILD_BENCH=OFF -DREEFMAP_WITH_OPEN3D=OFF \
  "${linker[@]}"
cmake --build "$build" -j"$(nproc)" --target fuzz_all
