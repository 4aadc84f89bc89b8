#!/usr/bin/env bash
# Builds the libFuzzer targets of tests/fuzz (every file parser and DDS sample check) with clang
# and the address and undefined-behaviour sanitizers in build-asan/ (the folder the ASan + UBSan
# unit run of scripts/test.sh uses, so the two share one configuration), then runs each for SECONDS
# (default 20) from its seed corpus in tests/fuzz/corpus/<target>/ and prints the executions per
# target. Any crash, sanitizer report, leak or hang fails (exit 1) and prints the input's path and
# the command that replays it. Add that input to the target's corpus with the fix:
# fuzz_corpus_test then replays it in the normal suite.
#   scripts/fuzz.sh [SECONDS]
set -euo pipefail
cd "$(dirname "$0")/.."
seconds="${1:-20}"
case "$seconds" in '' | *[!0-9]*) echo "fuzz.sh: SECONDS = '$seconds': must be a whole number" >&2; exit 2 ;; esac
jobs="${DOCKPLAN_JOBS:-$(nproc)}"
targets=(urdf joint_limits srdf study scenario analysis_json dds_samples)
dir=build-asan
# Third-party reports only, each entry with its reason (tests/sanitizers/).
export LSAN_OPTIONS="suppressions=$PWD/tests/sanitizers/lsan.supp print_suppressions=0"
export UBSAN_OPTIONS="suppressions=$PWD/tests/sanitizers/ubsan.supp print_stacktrace=1 halt_on_error=1"

# The same configuration as scripts/test.sh --sanitize address,undefined (reconfiguring with
# other options would rebuild the folder).
mkdir -p "$dir"
cmake -S . -B "$dir" -DCMAKE_BUILD_TYPE=Release -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ \
  -DDOCKPLAN_BUILD_TESTS=ON -DDOCKPLAN_BUILD_FUZZ=ON -DDOCKPLAN_SANITIZE=address,undefined \
  >"$dir/fuzz-configure.log" 2>&1 || { cat "$dir/fuzz-configure.log"; exit 1; }
cmake --build "$dir" -j"$jobs" --target fuzz_targets >"$dir/fuzz-build.log" 2>&1 ||
  { tail -50 "$dir/fuzz-build.log"; exit 1; }

failed=()
printf '%-14s %12s %10s  %s\n' target executions exec/s result
for target in "${targets[@]}"; do
  work=$dir/fuzz/corpus/$target
  crashes=$dir/fuzz/crashes/$target
  rm -rf "$crashes"
  mkdir -p "$work" "$crashes"
  log=$dir/fuzz/$target.log
  binary=$dir/tests/fuzz/fuzz_$target
  status=ok
  # The working corpus grows in $dir/fuzz/; the seeds in the repository stay as committed.
  if ! "$binary" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 \
      -print_final_stats=1 -artifact_prefix="$crashes/" "$work" "tests/fuzz/corpus/$target" >"$log" 2>&1; then
    status="CRASH (log: $log)"
    failed+=("$target")
  fi
  executions=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)
  rate=$(sed -n 's/^stat::average_exec_per_sec: *//p' "$log" | tail -1)
  printf '%-14s %12s %10s  %s\n' "$target" "${executions:-?}" "${rate:-?}" "$status"
  if [ "$status" != ok ]; then
    # libFuzzer names the kept input crash-*, leak-*, timeout-* or oom-*.
    found=0
    for input in "$crashes"/*; do
      [ -f "$input" ] || continue
      found=1
      echo "  input:  $input"
      echo "  replay: $binary $input"
    done
    [ "$found" = 1 ] || echo "  no input kept (the target failed before fuzzing; see the log)"
    grep -m1 -E '^(==[0-9]+==ERROR|SUMMARY|.*runtime error)' "$log" | sed 's/^/  /' || true
  fi
done
if [ ${#failed[@]} -gt 0 ]; then
  echo "fuzz.sh: crashes in: ${failed[*]}" >&2
  exit 1
fi
echo "fuzz.sh: ${#targets[@]} targets, ${seconds} s each, no crash"
