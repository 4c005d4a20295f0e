#!/usr/bin/env bash
# The whole test suite: installs what is missing, builds, runs every unit and
# integration test, then the I/O and server tests again under ASan + UBSan.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh

jobs=${ADIT_JOBS:-$(nproc)}
export CTEST_OUTPUT_ON_FAILURE=1
summary=()
total_pass=0
total_fail=0

run_ctest() {  # run_ctest DIR LABEL
  local dir=$1 label=$2 log
  log=$(mktemp)
  set +e
  ctest --test-dir "$dir" -j"$jobs" --timeout 900 2>&1 | tee "$log"
  local rc=${PIPESTATUS[0]}
  set -e
  local line pass fail totalc
  line=$(grep -E "tests passed, [0-9]+ tests failed out of [0-9]+" "$log" | tail -n1 || true)
  totalc=$(sed -E 's/.*out of ([0-9]+).*/\1/' <<<"$line")
  fail=$(sed -E 's/.*passed, ([0-9]+) tests failed.*/\1/' <<<"$line")
  if [ -z "$line" ]; then totalc=0; fail=1; fi
  pass=$((totalc - fail))
  total_pass=$((total_pass + pass))
  total_fail=$((total_fail + fail))
  summary+=("$label: $pass passed, $fail failed")
  rm -f "$log"
  return $rc
}

status=0
echo "== build (Release, -Werror) =="
scripts/build.sh build
run_ctest build "main build" || status=1

echo "== build (ASan + UBSan: the I/O layer, the server and their tests) =="
# Only the instrumented targets and what they link are built here; test_server drives the
# instrumented adit-server binary through real sockets.
ADIT_TARGETS="test_io test_server fuzz_replays" \
  scripts/build.sh build-asan -DADIT_SANITIZE=ON
ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1 \
  run_ctest build-asan "sanitizer build" || status=1

echo
for s in "${summary[@]}"; do echo "$s"; done
echo "total: $total_pass passed, $total_fail failed"
exit $status
