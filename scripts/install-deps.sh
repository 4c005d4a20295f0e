#!/usr/bin/env bash
# Installs the Debian 12 packages Adit builds, tests and benchmarks with.
# Safe to re-run: packages already present are skipped, and apt is only
# consulted when something is missing.
set -euo pipefail

packages=(
  # toolchain
  build-essential cmake ccache clang-format pkg-config git
  # engine
  libpcl-dev libeigen3-dev libflann-dev liboctomap-dev liblzf-dev
  libgeographiclib-dev libproj-dev proj-bin libtbb-dev libembree-dev
  libceres-dev
  # server, apps and tests
  libboost-dev nlohmann-json3-dev libspdlog-dev libcli11-dev
  libgtest-dev libgmock-dev libbenchmark-dev curl
  # independent readers and the benchmark peer
  python3 python3-open3d python3-numpy python3-matplotlib
  # fuzzing (bench/fuzz/run): clang with libFuzzer and the sanitizer runtimes
  clang libclang-rt-14-dev
  # web viewer: three.js served by adit-server; its browser test (headless chromium
  # driven through chromedriver by selenium)
  libjs-three chromium chromium-driver python3-selenium
)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages present"
  exit 0
fi

if [ "$(id -u)" -ne 0 ]; then
  echo "install-deps: missing packages: ${missing[*]}" >&2
  echo "install-deps: run this script as root (or: sudo $0)" >&2
  exit 1
fi

echo "install-deps: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
apt-get update -q
apt-get install -y -q --no-install-recommends "${missing[@]}"
