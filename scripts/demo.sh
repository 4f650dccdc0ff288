#!/usr/bin/env bash
# The main job: installs what running a scenario needs, builds the four binaries it runs, and runs
# the default scenario as separate processes over DDS. Tests and their packages: scripts/test.sh.
# Usage: scripts/demo.sh [SCENARIO] [extra `herd run` flags]
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/install-deps.sh --run
BUILD_DIR=${BUILD_DIR:-build}
# Tests off: no test is compiled and GTest is not needed. Release: without debug information the
# compile takes half the CPU time. scripts/test.sh turns the tests on again in the same build
# directory, with debug information (RelWithDebInfo), and so compiles everything once more.
cmake -S . -B "$BUILD_DIR" -DCMAKE_BUILD_TYPE=Release -DHERD_WITH_TESTS=OFF >/dev/null
cmake --build "$BUILD_DIR" -j"$(nproc)" --target herd herd-world herd-sheep herd-sheepdog
scenario=${1:-scenarios/open_field.yaml}
shift || true
# A killed earlier run can leave Fast DDS shared-memory files behind.
fastdds shm clean >/dev/null 2>&1 || true
exec "$BUILD_DIR/bin/herd" run "$scenario" "$@"
