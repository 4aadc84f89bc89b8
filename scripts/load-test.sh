#!/usr/bin/env bash
# load-test.sh [--security] [--shared-client] [SECONDS [CLIENTS]]: the plan service under load
# while its docking controller servos at 1 kHz against the simulated arm's bridge (1 kHz), on the
# lab arm (models/hitl_4dof.urdf, models/studies/hitl.yaml). Runs `dockplan serve --rate 1000`,
# `dockplan bridge --device sim --rate 1000` and a scripted `dockplan vehicle` far up the path,
# sends START, then `dockplan plan-bench --clients CLIENTS --seconds SECONDS` [60, 16] with the
# service's RSS sampled and the setpoint stream timed; prints plan-bench's JSON and the phase at
# the end.
#   --shared-client  the client threads share one PlanClient instead of one each
#   --security       a fresh test keystore (scripts/make-security.sh); every process runs with
#                    its enclave
# The controller's tick thread and the setpoint reader's DDS threads run SCHED_FIFO at
# DOCKPLAN_LOAD_PRIORITY (default 80), as a real-time controller and bridge are deployed; 0 runs
# them on the default scheduler (then the figure is mostly the scheduler's, not the controller's).
# Inside its own network namespace (unshare -n) when allowed; loopback only either way. Needs a
# Release build in ./build (DOCKPLAN_BUILD overrides).
set -euo pipefail
cd "$(dirname "$0")/.."
root=$(pwd)

security=0
shared=0
while [ $# -gt 0 ]; do
  case "$1" in
    --security) security=1; shift ;;
    --shared-client) shared=1; shift ;;
    *) break ;;
  esac
done
seconds="${1:-60}"
clients="${2:-16}"
exe="${DOCKPLAN_BUILD:-$root/build}/apps/dockplan"
[ -x "$exe" ] || { echo "load-test.sh: no $exe; build first (scripts/build.sh)" >&2; exit 1; }

if [ -z "${DOCKPLAN_LOAD_NETNS:-}" ] && unshare -n true 2>/dev/null; then
  export DOCKPLAN_LOAD_NETNS=1
  args=()
  [ "$security" = 1 ] && args+=(--security)
  [ "$shared" = 1 ] && args+=(--shared-client)
  exec unshare -n bash -c 'ip link set lo up && exec "$@"' _ "$0" "${args[@]}" "$seconds" "$clients"
fi

domain="${DOCKPLAN_LOAD_DOMAIN:-7}"
priority="${DOCKPLAN_LOAD_PRIORITY:-80}"
work=$(mktemp -d /tmp/dockplan-load.XXXXXX)
pids=()
cleanup() {
  for pid in "${pids[@]}"; do kill -TERM "$pid" 2>/dev/null || true; done
  for pid in "${pids[@]}"; do wait "$pid" 2>/dev/null || true; done
  rm -rf "$work"
}
trap cleanup EXIT

sec=()
if [ "$security" = 1 ]; then
  "$root/scripts/make-security.sh" "$work/keys" >/dev/null
  sec=(--security "$work/keys/enclaves")
fi
dds=(--domain "$domain" "${sec[@]}")
model="$root/models/hitl_4dof.urdf"

"$exe" serve --model "$model" --study "$root/models/studies/hitl.yaml" --rate 1000 --realtime-priority "$priority" "${dds[@]}" \
  2>"$work/serve.log" &
serve_pid=$!
pids+=("$serve_pid")
"$exe" bridge --device sim --model "$model" --rate 1000 "${dds[@]}" 2>"$work/bridge.log" &
pids+=($!)

# The optimal path (waits for the service's analysis), then a vehicle on it that reaches the grasp
# point well after the run: the controller servos all along.
plan=$("$exe" plan --heading 180 --pitch 0 --json --timeout 900 "${dds[@]}" 2>&1) || {
  echo "load-test.sh: no plan: $plan" >&2; tail -5 "$work/serve.log" >&2; exit 1; }
read -r u v s < <(python3 -c 'import json,sys; t=sys.stdin.read(); a=json.loads(t[t.find("{"):]); i=a["optimal"]["inscribed"]; print(i["u_m"], i["v_m"], a["nominal_pose"]["s_m"])' <<<"$plan")
speed=0.05
lead=$(python3 -c "print($seconds + 60)")
start_s=$(python3 -c "print($s - $speed * $lead)")
"$exe" vehicle --model "$model" --heading 180 --pitch 0 --offset "$u" "$v" --start-s "$start_s" --speed "$speed" \
  --rate 10 --duration "$(python3 -c "print($lead + 30)")" "${dds[@]}" 2>"$work/vehicle.log" &
pids+=($!)
sleep 2

operator=("${sec[@]}")
"$exe" command start --heading 180 --pitch 0 --timeout 30 --domain "$domain" "${operator[@]}" >&2
sleep 5  # preparation: the arm moves to the nominal pose, then servoing
# A RESET while servoing is refused and names the phase: a probe that changes nothing.
{ "$exe" command reset --timeout 5 --domain "$domain" "${operator[@]}" --json 2>/dev/null || true; } | grep -q SERVOING \
  || echo "load-test.sh: note: not SERVOING yet when the load starts (see the phase at the end)" >&2

echo "load-test.sh: plan-bench --clients $clients --seconds $seconds, security $([ "$security" = 1 ] && echo on || echo off), SCHED_FIFO $priority, load average $(cut -d' ' -f1-3 /proc/loadavg)" >&2
status=0
"$exe" plan-bench --clients "$clients" --seconds "$seconds" --service-pid "$serve_pid" --setpoint-rate 1000 \
  --monitor-priority "$priority" $([ "$shared" = 1 ] && echo --shared-client) --json "${dds[@]}" || status=$?
{ "$exe" command reset --timeout 5 --domain "$domain" "${operator[@]}" --json 2>/dev/null || true; } \
  | sed 's/^/load-test.sh: phase at the end (a RESET probe, refused while servoing): /' >&2
exit "$status"
