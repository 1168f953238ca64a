#!/usr/bin/env bash
# The README's first command. On a fresh Debian 12 machine: installs what is missing, builds,
# launches the four services on the default humanoid with the ball scenario, moves the ball
# mid-run from a separate process, and ends with the summary printed and written to
# out/demo/summary.json, the figures beside it (out/ is ignored by git).
#   deploy/demo.sh [--domain N]
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build=${BUILD_DIR:-$root/build}
out=$root/out/demo
domain_args=()
if [[ "${1:-}" == "--domain" ]]; then domain_args=(--domain "$2"); fi

"$root/deploy/install-deps.sh" --runtime-only
cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=Release > /dev/null
cmake --build "$build" -j "${JOBS:-2}" --target clearance clearance-robot-state clearance-proximity \
  clearance-controller clearance-sequencer
bin=$build/bin
config=$root/config/deployments/humanoid.yaml
rm -rf "$out" && mkdir -p "$out"

echo "demo: launching the four services (logs in $out/logs)"
"$bin/clearance" launch --config "$config" --scenario "$root/config/scenarios/ball_obstacle.yaml" \
  --record "$out" "${domain_args[@]}" > "$out/launch.json" &
launch=$!
trap 'kill -TERM $launch 2>/dev/null || true; wait $launch 2>/dev/null || true' INT TERM

# Polls COMMAND... every 50 ms until it succeeds, the launcher exits, or 30 s have passed.
wait_for() {
  for _ in $(seq 1 600); do
    "$@" && return 0
    kill -0 $launch 2> /dev/null || return 1
    sleep 0.05
  done
  return 1
}

# Progress: the sequencer's steps as they fire (once the launcher has created its log).
wait_for test -e "$out/logs/sequencer.log" || true
tail -n +1 -f "$out/logs/sequencer.log" --pid=$launch 2> /dev/null | grep --line-buffered "step\|done" |
  sed -u 's/^/demo: /' &

# Wait until the four answer and read where the sequencer placed the ball (in the hand's path;
# its pose is on the obstacle topic). Then, mid-run and from this separate process, lift it 5 cm
# once the sequencer has fired the return swing (t = 3 s): a fixed moment of the scenario, so that
# every run shows the same thing (README, "The two commands": lifted earlier, the hand can stay
# held at the ball to the end of the run).
for _ in $(seq 1 60); do
  "$bin/clearance" status --config "$config" --timeout 3 "${domain_args[@]}" > /dev/null 2>&1 && break
  kill -0 $launch 2> /dev/null || break
done
if pose=$("$bin/clearance" echo obstacles --config "$config" --count 1 --timeout 5 "${domain_args[@]}" 2> /dev/null); then
  moved=$(python3 -c 'import json,sys; o=json.loads(sys.argv[1]); p=o["pose"]; print(f"{p[0]:.3f},{p[1]:.3f},{p[2]+0.05:.3f}")' "$pose")
  wait_for grep -q "step return" "$out/logs/sequencer.log" || true
  "$bin/clearance" pub obstacle move --config "$config" --name ball --radius 0.125 --position "$moved" \
    --activation 0.1 "${domain_args[@]}" && echo "demo: moved the ball to $moved from another process"
fi
wait $launch && code=0 || code=$?
trap - INT TERM
python3 - "$out/summary.json" <<'PY'
import json, sys
d = json.load(open(sys.argv[1]))
print(f"demo: scenario {d['scenario']}: success {d['success']}, collisions {d['collisions']}, "
      f"min distance {d['min_distance']['value']:.4f} m ({d['min_distance']['pair']})")
lat = d.get("latency_us", {})
print(f"demo: latency state -> command: median {lat.get('median', float('nan')):.0f} us, "
      f"p99 {lat.get('p99', float('nan')):.0f} us, max {lat.get('max', float('nan')):.0f} us; "
      f"deadline misses {d['deadline_misses']}")
for line in d["success_report"]:
    print("demo:   " + line)
PY
echo "demo: summary in $out/summary.json, time series in $out/timeseries.csv, logs in $out/logs"
exit $code
