#!/usr/bin/env bash
# Installs the Debian bookworm packages herd needs, when any is missing. Idempotent; needs root
# (or sudo) only when something must be installed.
# Usage: scripts/install-deps.sh [--run | --all]
#   --run  what building the binaries and running a scenario needs (scripts/demo.sh, the image)
#   --all  that and everything the tests need (default; scripts/test.sh, scripts/build.sh)
set -euo pipefail

set_name=${1:---all}
case "$set_name" in
  --run | --all) ;;
  *) echo "install-deps.sh: unknown option '$set_name' (expected --run or --all)" >&2; exit 2 ;;
esac

# Building and running: the compiler, Fast DDS and its code generator, the libraries herd links,
# OpenSSL (herd keys and the credential checks, as Fast DDS's security plugins), cpp-httplib
# (herd view, linked into herd) and matplotlib (herd run draws trajectory.png and timeline.png).
run_packages=(
  build-essential cmake ninja-build pkgconf
  libfastrtps-dev libfastcdr-dev fastddsgen fastdds-tools
  libeigen3-dev libspdlog-dev libyaml-cpp-dev libcli11-dev nlohmann-json3-dev
  libssl-dev libcpp-httplib-dev
  python3-matplotlib
  # the Python SDK (python/, built with /usr/bin/python3): pybind11 and the headers of
  # Debian's Python; numpy is optional for an agent
  pybind11-dev python3-dev python3-numpy
)
test_packages=(
  libgtest-dev libgmock-dev
  # separate hosts and containers: scripts/netns-cluster.sh (namespaces, loss), scripts/gen-compose.sh
  # and the compose test (docker-compose validates a file without an engine)
  iproute2 nftables python3-yaml docker-compose
  # a second DDS vendor for the interop tests (tests/interop): Cyclone DDS, its idlc (in -tools,
  # only a Recommends of -dev), cJSON for the client's JSON lines, and libyaml for the C sheep
  # that reads the scenario text
  cyclonedds-dev cyclonedds-tools libcjson-dev libyaml-dev
  # the browser tests: Debian's Chromium, driven by playwright-core from npm (no browser is ever
  # downloaded)
  chromium curl
)

packages=("${run_packages[@]}")
[ "$set_name" = --all ] && packages+=("${test_packages[@]}")

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
# herd export and the browser tests run on Node.js; its npm installs their modules at build time
# (npm ci). A machine that already has node and npm (of any origin) keeps them.
if [ "$set_name" = --all ]; then
  command -v node >/dev/null 2>&1 || missing+=(nodejs)
  command -v npm >/dev/null 2>&1 || missing+=(npm)
fi
[ ${#missing[@]} -eq 0 ] && exit 0

echo "installing: ${missing[*]}"
sudo_cmd=()
[ "$(id -u)" -eq 0 ] || sudo_cmd=(sudo)
export DEBIAN_FRONTEND=noninteractive
"${sudo_cmd[@]}" apt-get update -q
"${sudo_cmd[@]}" apt-get install -y -q --no-install-recommends "${missing[@]}"
