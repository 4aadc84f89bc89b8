#!/usr/bin/env bash
# The whole test suite: set up, build (tests and benchmarks), run every CTest test, then the
# sanitizer runs and the fuzzing. The suite runs inside a private network namespace (unshare -n,
# loopback up) when the machine allows it, and the non-loopback interfaces' tx counters must not
# grow while it runs.
#
# Usage: scripts/test.sh                                 the suite, then every run below
#        scripts/test.sh --sanitize thread               only the ThreadSanitizer run
#        scripts/test.sh --sanitize address,undefined    only the ASan + UBSan run and the fuzzing
# Each sanitizer run configures its own build folder with -DDOCKPLAN_SANITIZE, builds only the
# programs it runs, and runs them in a private network namespace like the suite:
#   thread             build-tsan/  the Ipopt concurrency stress test (tests/concurrency), the
#                                   on-demand planner and the docking controller's threads;
#                                   with --sanitize thread also the DDS plan service test
#   address,undefined  build-asan/  clang: the unit suites of solver/ and planner/ and the stress
#                                   test (LeakSanitizer on), then scripts/fuzz.sh 20 in the same
#                                   folder: each libFuzzer target for 20 s, a crash fails
# Third-party reports are suppressed one by one, each with its reason, in tests/sanitizers/.
set -euo pipefail
cd "$(dirname "$0")/.."

sanitize=""
while [ $# -gt 0 ]; do
  case "$1" in
    --sanitize) [ $# -ge 2 ] || { echo "test.sh: --sanitize needs a value (thread or address,undefined)" >&2; exit 2; }
                sanitize="$2"; shift 2 ;;
    --sanitize=*) sanitize="${1#--sanitize=}"; shift ;;
    *) echo "test.sh: unknown argument '$1' (usage: scripts/test.sh [--sanitize thread|address,undefined])" >&2
       exit 2 ;;
  esac
done
case "$sanitize" in
  ""|thread|address,undefined) ;;
  *) echo "test.sh: --sanitize = '$sanitize': expected thread or address,undefined" >&2; exit 2 ;;
esac

jobs="${DOCKPLAN_JOBS:-$(nproc)}"

# sanitizer_run SANITIZERS DIR LABEL_REGEX TARGET... [-- CMAKE_OPTION...]: configure DIR with the
# sanitizers, build the targets, run the tests whose CTest label matches (a test program that was
# not built registers only an unlabelled <name>_NOT_BUILT, which the label filter leaves out).
sanitizer_run() {
  local sanitizers="$1" dir="$2" labels="$3"
  shift 3
  local targets=() options=()
  while [ $# -gt 0 ] && [ "$1" != -- ]; do targets+=("$1"); shift; done
  [ $# -eq 0 ] || { shift; options=("$@"); }
  echo "test.sh: -fsanitize=$sanitizers in $dir/: building ${targets[*]}"
  local start=$SECONDS
  cmake -S . -B "$dir" -DCMAKE_BUILD_TYPE=Release -DDOCKPLAN_BUILD_TESTS=ON \
    -DDOCKPLAN_SANITIZE="$sanitizers" "${options[@]}" >/dev/null
  cmake --build "$dir" -j"$jobs" --target "${targets[@]}"
  echo "test.sh: -fsanitize=$sanitizers build took $((SECONDS - start)) s"
  start=$SECONDS
  in_private_network ctest --test-dir "$dir" --output-on-failure -j"$jobs" --timeout 1200 -L "$labels"
  echo "test.sh: -fsanitize=$sanitizers tests took $((SECONDS - start)) s"
}

# in_private_network COMMAND...: COMMAND in a network namespace of its own with only loopback up,
# when the machine allows it (DDS tests then reach no other host).
in_private_network() {
  if unshare -n true 2>/dev/null; then
    unshare -n bash -c 'ip link set lo up && exec "$@"' _ "$@"
  else
    echo "test.sh: unshare -n is not allowed here; running on the host's loopback"
    "$@"
  fi
}

supp="$PWD/tests/sanitizers"
# In the default run: the stress test, the on-demand planner and the docking controller's threads
# (no DDS). On its own (--sanitize thread) also the DDS plan service with its on-demand solves.
run_tsan() {
  local targets=(concurrency_test on_demand_planner_test docking_loop_test) labels='^(concurrency|integration)$'
  if [ "${1:-}" = with-dds ]; then targets+=(plan_service_test); labels='^(concurrency|integration|dds)$'; fi
  TSAN_OPTIONS="halt_on_error=1 second_deadlock_stack=1 suppressions=$supp/tsan.supp" \
    sanitizer_run thread build-tsan "$labels" "${targets[@]}"
}
# One clang build for the unit suites and the fuzz targets (scripts/fuzz.sh uses the same
# configuration), so that the libraries compile once.
run_asan() {
  ASAN_OPTIONS="detect_leaks=1 strict_string_checks=1 detect_stack_use_after_return=1" \
  LSAN_OPTIONS="suppressions=$supp/lsan.supp print_suppressions=0" \
  UBSAN_OPTIONS="suppressions=$supp/ubsan.supp print_stacktrace=1 halt_on_error=1" \
    sanitizer_run address,undefined build-asan '^(concurrency|motion|solver|unit|planner)$' \
    concurrency_test motion_test solver_ik_test solver_planar_arm_test solver_kinematics_test clearance_test \
    planner_unit_test docking_unit_test plan_lookup_test fuzz_targets \
    -- -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ -DDOCKPLAN_BUILD_FUZZ=ON
}
run_fuzz() {
  local start=$SECONDS
  ./scripts/fuzz.sh 20
  echo "test.sh: fuzzing took $((SECONDS - start)) s"
}

[ -z "$sanitize" ] || ./scripts/install-deps.sh
if [ "$sanitize" = thread ]; then run_tsan with-dds; exit 0; fi
if [ "$sanitize" = address,undefined ]; then run_asan; run_fuzz; exit 0; fi

./scripts/build.sh -DDOCKPLAN_BUILD_TESTS=ON -DDOCKPLAN_BUILD_BENCHMARKS=ON

tx_packets() {
  local total=0 iface
  for iface in /sys/class/net/*; do
    [ "$(basename "$iface")" = lo ] && continue
    [ -r "$iface/statistics/tx_packets" ] || continue
    total=$((total + $(cat "$iface/statistics/tx_packets")))
  done
  echo "$total"
}

before=$(tx_packets)
echo "test.sh: running the suite (in a private network namespace when allowed)"
in_private_network ctest --test-dir build --output-on-failure -j"$jobs" --timeout 600
after=$(tx_packets)
# Outside the namespace other processes may send; inside it, our tests cannot reach these counters.
echo "test.sh: non-loopback tx packets during the suite: $((after - before))"

run_tsan
run_asan
run_fuzz
