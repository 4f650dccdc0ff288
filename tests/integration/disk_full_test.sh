#!/bin/bash
# A full disk is an error, never a success: `herd run` into a 60 kB tmpfs, in process and over
# DDS, must exit 3 with a message naming the file that could not be written. Needs root and
# mount(8); skipped (77) otherwise.
#
# Usage: disk_full_test.sh HERD_EXE SOURCE_DIR OUT_DIR DOMAIN
set -u
herd=$1 src=$2 out=$3 domain=$4
failures=0
fail() { echo "FAIL: $*" >&2; failures=$((failures + 1)); }

if [ "$(id -u)" -ne 0 ]; then
  echo "SKIP: mounting a small tmpfs needs root"
  exit 77
fi
rm -rf "$out"
mkdir -p "$out/full"
if ! mount -t tmpfs -o size=60k tmpfs "$out/full" 2> "$out/mount.err"; then
  echo "SKIP: cannot mount a tmpfs here: $(cat "$out/mount.err")"
  exit 77
fi
trap 'umount "$out/full"' EXIT

# $1: a name; the rest: herd run's arguments. Expects exit 3 and the run directory in the message.
expect_write_failure() {
  local name=$1
  shift
  "$herd" run "$src/scenarios/open_field.yaml" --out "$out/full/$name" --no-plot "$@" \
    > "$out/$name.out" 2> "$out/$name.err"
  local rc=$?
  [ "$rc" -eq 3 ] || fail "$name: exit $rc, expected 3"
  grep -q "$out/full/$name/[a-z_.]*: .*No space left on device" "$out/$name.err" ||
    fail "$name: no message names the file that could not be written: $(tail -3 "$out/$name.err")"
  grep -q "goal reached" "$out/$name.out" && fail "$name: reported 'goal reached'"
}

expect_write_failure in_process --in-process
rm -rf "$out/full/in_process"
expect_write_failure dds --domain "$domain"

[ "$failures" -eq 0 ] && echo "disk_full: ok" || echo "disk_full: $failures failure(s)"
[ "$failures" -eq 0 ]
