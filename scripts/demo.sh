#!/usr/bin/env bash
# The main job: installs what running a scenario needs, builds the four binaries it runs, and runs
# the default scenario as separate processes over DDS. Tests and their packages: scripts/test.sh.
# Usage: scripts/demo.sh [SCENARIO] [extra `herd run` flags]
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/install-deps.sh --run
BUILD_DIR=${BUILD_DIR:-build}
# Ninja for a new build directory: it keeps both cores busy across the libraries' boundaries,
# where make waits for each library to be finished. An existing directory keeps its generator.
export CMAKE_GENERATOR=${CMAKE_GENERATOR:-Ninja}
# Tests off: no test is compiled and GTest is not needed. Release without debug information (half
# the compile's CPU time), at -O2 as bench.sh's figures are measured and Debian builds its
# packages (-O3, CMake's Release default, takes a tenth more). scripts/test.sh turns the tests on
# in the same build directory, with debug information (RelWithDebInfo), and compiles it all again.
cmake -S . -B "$BUILD_DIR" -DCMAKE_BUILD_TYPE=Release -DCMAKE_CXX_FLAGS_RELEASE="-O2 -DNDEBUG" \
      -DHERD_WITH_TESTS=OFF >/dev/null
cmake --build "$BUILD_DIR" -j"$(nproc)" --target herd herd-world herd-sheep herd-sheepdog
scenario=${1:-scenarios/open_field.yaml}
shift || true
# A killed earlier run can leave Fast DDS shared-memory files behind.
fastdds shm clean >/dev/null 2>&1 || true
exec "$BUILD_DIR/bin/herd" run "$scenario" "$@"
