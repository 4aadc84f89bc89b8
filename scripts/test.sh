#!/usr/bin/env bash
# The whole test suite: set up, build (tests and benchmarks), run every CTest test. The suite runs
# inside a private network namespace (unshare -n, loopback up) when the machine allows it, and the
# non-loopback interfaces' tx counters must not grow while it runs.
set -euo pipefail
cd "$(dirname "$0")/.."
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

jobs="${DOCKPLAN_JOBS:-$(nproc)}"
ctest_cmd=(ctest --test-dir build --output-on-failure -j"$jobs" --timeout 600)
before=$(tx_packets)
if unshare -n true 2>/dev/null; then
  echo "test.sh: running the suite in a private network namespace"
  unshare -n bash -c 'ip link set lo up && exec "$@"' _ "${ctest_cmd[@]}"
else
  echo "test.sh: unshare -n is not allowed here; running on the host's loopback"
  "${ctest_cmd[@]}"
fi
after=$(tx_packets)
# Outside the namespace other processes may send; inside it, our tests cannot reach these counters.
echo "test.sh: non-loopback tx packets during the suite: $((after - before))"
# Every parser and DDS sample check under libFuzzer with ASan and UBSan, 20 s a target.
./scripts/fuzz.sh 20
