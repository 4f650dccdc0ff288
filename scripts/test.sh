#!/usr/bin/env bash
# Installs what is missing, builds, and runs the whole test suite with ctest.
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/build.sh
fastdds shm clean >/dev/null 2>&1 || true
cd "${BUILD_DIR:-build}"
ctest --output-on-failure --timeout 600 "$@"
