#!/usr/bin/env bash
# Installs what is missing (tests included) and builds everything, tests included, into build/
# (or $BUILD_DIR).
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/install-deps.sh --all
BUILD_DIR=${BUILD_DIR:-build}
# Ninja for a new build directory (as demo.sh); an existing one keeps its generator.
export CMAKE_GENERATOR=${CMAKE_GENERATOR:-Ninja}
# Tests on explicitly: a build directory that scripts/demo.sh configured has them off.
cmake -S . -B "$BUILD_DIR" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DHERD_WITH_TESTS=ON >/dev/null
cmake --build "$BUILD_DIR" -j"$(nproc)"
