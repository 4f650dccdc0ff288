#!/usr/bin/env bash
# scripts/sanitize.sh [address,undefined|thread]: builds herd with sanitizers (cmake -DHERD_SANITIZE)
# into build-asan or build-tsan (or $BUILD_DIR), then runs what passes clean under them: under
# ASan+UBSan the unit, cli-unit, dds and protocol labels and one open_field run; under TSan the
# dds label and one open_field run. Every process writes its reports to $DIR/sanitizer-logs/ (the
# world and agents of a run too, since they inherit the options); any report there fails the script.
# Suppressions (tests/sanitizers/) name Fast DDS internals only; each says why.
set -euo pipefail
cd "$(dirname "$0")/.."
SRC=$PWD
KIND=${1:-address,undefined}
case "$KIND" in
  address,undefined | undefined,address | address | undefined)
    DIR=${BUILD_DIR:-build-asan}
    LABELS='^(unit|cli-unit|dds|protocol)$'
    TARGETS=(herd_unit_tests herd_world_tests herd_cli_tests herd_dds_tests herd_world_lifetime_tests
             herd_protocol_tests herd herd-world herd-sheep herd-sheepdog herd-rogue-agent) ;;
  thread)
    DIR=${BUILD_DIR:-build-tsan}
    LABELS='^dds$'
    TARGETS=(herd_dds_tests herd_world_lifetime_tests herd herd-world herd-sheep herd-sheepdog) ;;
  *) echo "usage: scripts/sanitize.sh [address,undefined|thread]" >&2; exit 2 ;;
esac
LAUNCHER=()
command -v ccache >/dev/null && LAUNCHER=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache -DCMAKE_C_COMPILER_LAUNCHER=ccache)
# No Python module: an instrumented shared object cannot be loaded into an uninstrumented python.
cmake -S . -B "$DIR" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DHERD_WITH_TESTS=ON -DHERD_WITH_PYTHON=OFF \
  -DHERD_PRECOMPILED_HEADERS=OFF -DHERD_SANITIZE="$KIND" "${LAUNCHER[@]}" >/dev/null
SECONDS=0
cmake --build "$DIR" -j"$(nproc)" --target "${TARGETS[@]}"
echo "sanitize.sh: built in ${SECONDS} s"

LOGS=$SRC/$DIR/sanitizer-logs
rm -rf "$LOGS" && mkdir -p "$LOGS"
# new_delete_type_mismatch=0: Fast DDS deletes its statistics readers through a smaller base class
# (docs/troubleshooting.md, "Sanitizer builds").
export ASAN_OPTIONS="detect_leaks=1:new_delete_type_mismatch=0:log_path=$LOGS/asan"
export LSAN_OPTIONS="suppressions=$SRC/tests/sanitizers/lsan.supp:print_suppressions=0"
export UBSAN_OPTIONS="halt_on_error=1:print_stacktrace=1:log_path=$LOGS/ubsan"
export TSAN_OPTIONS="halt_on_error=1:second_deadlock_stack=1:suppressions=$SRC/tests/sanitizers/tsan.supp:log_path=$LOGS/tsan"
fastdds shm clean >/dev/null 2>&1 || true
status=0
SECONDS=0
(cd "$DIR" && ctest -L "$LABELS" --output-on-failure --timeout 900) || status=$?
echo "sanitize.sh: ctest -L '$LABELS' in ${SECONDS} s (status $status)"
SECONDS=0
run_status=0
"$DIR/bin/herd" run scenarios/open_field.yaml --out "$DIR/sanitize-run" >"$LOGS/../sanitize-run.log" 2>&1 || run_status=$?
echo "sanitize.sh: herd run open_field in ${SECONDS} s (status $run_status: 0 goal reached)"
[ "$run_status" -eq 0 ] || { tail -20 "$LOGS/../sanitize-run.log"; status=1; }
if compgen -G "$LOGS/*" >/dev/null; then
  echo "sanitize.sh: sanitizer reports:" >&2
  for f in "$LOGS"/*; do echo "== $f" >&2; head -60 "$f" >&2; done
  status=1
fi
exit "$status"
