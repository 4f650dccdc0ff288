# What every benchmark under bench/ starts with (sourced, not run): the source tree, python3,
# the build directory and the herd binary in it, a scratch directory that goes at exit.
# shellcheck shell=bash

ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
PYTHON=/usr/bin/python3
[ -x "$PYTHON" ] || PYTHON="$(command -v python3)"

# absolute_dir DIR: DIR, taken from the source tree when it is relative.
absolute_dir() { case "$1" in /*) echo "$1" ;; *) echo "$ROOT/$1" ;; esac; }

# need_herd NAME BUILD: sets HERD to BUILD/bin/herd, or says that it is not built (exit 2).
need_herd() {
  HERD="$2/bin/herd"
  [ -x "$HERD" ] || { echo "$1: $HERD is not built (scripts/build.sh)" >&2; exit 2; }
}

# scratch_out NAME: sets OUT to a fresh directory under $TMPDIR, removed when the script exits.
scratch_out() {
  OUT="$(mktemp -d "${TMPDIR:-/tmp}/herd-$1.XXXXXX")"
  trap 'rm -rf "$OUT"' EXIT
}

# shm_clean: what a killed Fast DDS process may have left in shared memory.
shm_clean() { if command -v fastdds >/dev/null 2>&1; then fastdds shm clean >/dev/null 2>&1 || true; fi; }
