#!/usr/bin/env bash
# Installs what is missing (the test packages too), builds everything with the tests on (also in a
# build directory that scripts/demo.sh configured with them off), and runs the whole suite with ctest.
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/build.sh
fastdds shm clean >/dev/null 2>&1 || true
cd "${BUILD_DIR:-build}"
ctest --output-on-failure --timeout 600 "$@"
