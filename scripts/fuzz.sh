#!/usr/bin/env bash
# Builds the libFuzzer targets of tests/fuzz (every file parser and DDS sample check) with clang
# and the address and undefined-behaviour sanitizers, in build-fuzz/ (only the fuzz targets and
# the sources they exercise), then runs each for SECONDS (default 20) from its seed corpus in
# tests/fuzz/corpus/<target>/ and prints the executions per target. Any crash, sanitizer report,
# leak or hang fails (exit 1); the input is kept in build-fuzz/crashes/<target>/. Add it to the
# target's corpus with the fix: fuzz_corpus_test then replays it in the normal suite.
#   scripts/fuzz.sh [SECONDS]
set -euo pipefail
cd "$(dirname "$0")/.."
seconds="${1:-20}"
case "$seconds" in '' | *[!0-9]*) echo "fuzz.sh: SECONDS = '$seconds': must be a whole number" >&2; exit 2 ;; esac
jobs="${DOCKPLAN_JOBS:-$(nproc)}"
targets=(urdf joint_limits srdf study scenario analysis_json dds_samples)

launcher=()
if command -v ccache >/dev/null 2>&1; then
  launcher=(-DCMAKE_C_COMPILER_LAUNCHER=ccache -DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
fi
# Debug keeps assertions (Eigen's bounds checks among them); -O1 keeps the fuzzer fast.
mkdir -p build-fuzz
sanitize="-fsanitize=address,undefined -fno-sanitize-recover=undefined -fsanitize=fuzzer-no-link"
cmake -S . -B build-fuzz -DCMAKE_BUILD_TYPE=Debug -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ \
  "${launcher[@]}" -DDOCKPLAN_BUILD_FUZZ=ON -DDOCKPLAN_BUILD_TESTS=OFF -DDOCKPLAN_BUILD_BENCHMARKS=OFF \
  "-DCMAKE_C_FLAGS_DEBUG=-O1 -g -fno-omit-frame-pointer $sanitize" \
  "-DCMAKE_CXX_FLAGS_DEBUG=-O1 -g -fno-omit-frame-pointer $sanitize" >build-fuzz/configure.log 2>&1 ||
  { cat build-fuzz/configure.log; exit 1; }
cmake --build build-fuzz -j"$jobs" --target fuzz_targets >build-fuzz/build.log 2>&1 || { tail -50 build-fuzz/build.log; exit 1; }

failed=()
printf '%-14s %12s %10s  %s\n' target executions exec/s result
for target in "${targets[@]}"; do
  work=build-fuzz/corpus/$target
  crashes=build-fuzz/crashes/$target
  mkdir -p "$work" "$crashes"
  log=build-fuzz/$target.log
  status=ok
  # The working corpus grows in build-fuzz/; the seeds in the repository stay as committed.
  if ! "build-fuzz/tests/fuzz/fuzz_$target" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 \
      -print_final_stats=1 -artifact_prefix="$crashes/" "$work" "tests/fuzz/corpus/$target" >"$log" 2>&1; then
    status="CRASH (see $log, input in $crashes/)"
    failed+=("$target")
  fi
  executions=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)
  rate=$(sed -n 's/^stat::average_exec_per_sec: *//p' "$log" | tail -1)
  printf '%-14s %12s %10s  %s\n' "$target" "${executions:-?}" "${rate:-?}" "$status"
done
if [ ${#failed[@]} -gt 0 ]; then
  echo "fuzz.sh: crashes in: ${failed[*]}" >&2
  exit 1
fi
echo "fuzz.sh: ${#targets[@]} targets, ${seconds} s each, no crash"
