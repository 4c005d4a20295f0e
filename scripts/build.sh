#!/usr/bin/env bash
# Configures and builds Adit. Usage: scripts/build.sh [BUILD_DIR] [extra cmake args...]
# The default build dir is build/ (Release, warnings as errors). ADIT_TARGETS, when set,
# names the targets to build (default: all).
set -euo pipefail
cd "$(dirname "$0")/.."
dir=${1:-build}
shift || true
jobs=${ADIT_JOBS:-$(nproc)}
# ccache: key on paths relative to the checkout, so every clone shares the cache.
export CCACHE_BASEDIR="$PWD" CCACHE_NOHASHDIR=true
mkdir -p "$dir"
cmake -S . -B "$dir" -DADIT_WERROR=ON "$@" >"$dir/configure.log" 2>&1 || {
  cat "$dir/configure.log" >&2
  exit 1
}
targets=()
for t in ${ADIT_TARGETS:-}; do targets+=(--target "$t"); done
cmake --build "$dir" -j"$jobs" "${targets[@]}"
