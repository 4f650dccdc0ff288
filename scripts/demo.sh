#!/usr/bin/env bash
# The main job: install, build, and run the default scenario as separate processes over DDS.
# Usage: scripts/demo.sh [SCENARIO] [extra `herd run` flags]
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/build.sh
scenario=${1:-scenarios/open_field.yaml}
shift || true
# A killed earlier run can leave Fast DDS shared-memory files behind.
fastdds shm clean >/dev/null 2>&1 || true
exec build/bin/herd run "$scenario" "$@"
