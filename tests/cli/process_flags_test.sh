#!/usr/bin/env bash
# ctest: every process binary's command line, no DDS. A bad option or a missing required one
# exits 2 (bad input, docs/cli.md) with CLI11's message naming the option; --help exits 0.
# Usage: process_flags_test.sh BIN_DIR
set -uo pipefail

BIN="${1:?usage: process_flags_test.sh BIN_DIR}"
failures=0
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }

# expect STATUS PATTERN BINARY ARGS...: the binary exits STATUS and its stderr or stdout matches.
expect() {
  local want=$1 pattern=$2
  shift 2
  local out status
  out=$("$@" 2>&1)
  status=$?
  [ "$status" -eq "$want" ] || fail "$* exited $status, expected $want ($(head -c 300 <<<"$out"))"
  grep -q -- "$pattern" <<<"$out" || fail "$* printed no line matching '$pattern' ($(head -c 300 <<<"$out"))"
}

# Each with its required options, so that the unknown one is what CLI11 names.
expect 2 "--no-such-flag" "$BIN/herd-world" --scenario none.yaml --no-such-flag
expect 2 "--no-such-flag" "$BIN/herd-sheep" --id 1 --no-such-flag
expect 2 "--no-such-flag" "$BIN/herd-sheepdog" --no-such-flag
expect 2 "--no-such-flag" "$BIN/herd-static-endpoints" --out none.xml --no-such-flag
for b in herd-world herd-sheep herd-sheepdog herd-static-endpoints; do
  expect 0 "Usage" "$BIN/$b" --help
done
expect 2 "--id" "$BIN/herd-sheep"
expect 2 "--domain" "$BIN/herd-sheepdog" --domain 500
expect 2 "--no-such-flag" "$BIN/herd" run --no-such-flag

[ "$failures" -eq 0 ] && echo "every process: a bad option exits 2 naming it, --help exits 0"
exit $((failures > 0))
