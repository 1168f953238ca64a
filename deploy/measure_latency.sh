#!/usr/bin/env bash
# Latency of the distributed loop, measured where DESIGN.md says: robot-state's receive time of
# the command that answers state k minus its send time of state k (one clock). For 200 Hz and
# 1 kHz it prints:
#   1. the four services standing (feet, CoM, collision, posture) for SECONDS: latency median,
#      p99, max; robot-state's period jitter; deadline misses; each loop's cycle time; the
#      proximity lag;
#   2. the raw two-process round trip of the same topics with nothing computed between
#      (clearance_dds_round_trip against clearance_transport_echo, SCHED_FIFO 80 and 70 as the
#      deployment runs robot-state and the controller);
#   3. the platform's own wakeup latency (cyclictest, when rt-tests is installed), the floor
#      under every figure above.
# Each run's record (summary.json, timeseries.csv, logs/) stays in out/measure/<rate>/.
#   deploy/measure_latency.sh [SECONDS] [--domain N]
# MEASURE_RATES="200" measures one rate; MEASURE_DEPLOYMENT=FILE (in config/deployments/) another
# deployment than humanoid.yaml.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
bin=${BUILD_DIR:-$root/build}/bin
seconds=${1:-60}
shift || true
domain=${CLEARANCE_DOMAIN_ID:-0}
if [[ ${1:-} == --domain ]]; then domain=$2; fi
deployments=$root/config/deployments
qos=${CLEARANCE_QOS_PROFILES:-$root/config/qos/clearance.xml}
scenario=$(mktemp --suffix=.yaml)
cat > "$scenario" <<YAML
name: stand
duration: $seconds
tasks:
  - {name: left_foot, type: frame, frame: left_foot, level: 0}
  - {name: right_foot, type: frame, frame: right_foot, level: 0}
  - {name: com, type: com, axes: [x, y], level: 0}
  - {name: collision, type: collision, level: 1}
  - {name: posture, type: posture, level: 2, gain: 1.0}
YAML
echo_pid=
cleanup() {
  [[ -n $echo_pid ]] && kill "$echo_pid" 2>/dev/null && wait "$echo_pid" 2>/dev/null
  rm -f "$scenario" "$deployments"/.measure-*.yaml
  fastdds shm clean > /dev/null 2>&1 || true
}
trap cleanup EXIT

for rate in ${MEASURE_RATES:-200 1000}; do
  # A copy beside the original, so that its relative paths still resolve; removed at the end.
  copy=$deployments/.measure-$rate.yaml
  sed "s/^  rate_hz: .*/  rate_hz: $rate/" "$deployments/${MEASURE_DEPLOYMENT:-humanoid.yaml}" > "$copy"
  out=$root/out/measure/$rate  # summary.json, timeseries.csv, the services' logs
  rm -rf "$out"
  mkdir -p "$out"
  CLEARANCE_DOMAIN_ID=$domain CLEARANCE_QOS_PROFILES=$qos \
    "$bin/clearance" launch --config "$copy" --scenario "$scenario" --record "$out" > /dev/null
  python3 - "$out/summary.json" "$rate" <<'PY'
import json, sys
d = json.load(open(sys.argv[1])); rate = sys.argv[2]
l, j = d["latency_us"], d["period_jitter_us"]
print(f"{rate} Hz services: latency median {l.get('median', 0):.0f} us, p99 {l.get('p99', 0):.0f} us, "
      f"max {l.get('max', 0):.0f} us over {l.get('samples', 0)} commands; deadline misses "
      f"{d['deadline_misses']}; coasted states {d.get('coasted_states', 0)}")
print(f"{rate} Hz robot-state period jitter: median {j['median']:.0f} us, p99 {j['p99']:.0f} us, "
      f"max {j['max']:.0f} us over {j['samples']} periods")
print(f"{rate} Hz loop cycles (p50 / worst p99, us): " +
      ", ".join(f"{s} {c['p50']:.0f} / {c['p99_worst']:.0f}" for s, c in d["cycle_us"].items()))
print(f"{rate} Hz proximity lag (states): {d['proximity_lag_histogram']}")
PY
  rm -f "$copy"

  # The raw round trip: the echo as the controller runs (SCHED_FIFO 70), the sender as
  # robot-state (SCHED_FIFO 80), neither pinned (a pinned SCHED_FIFO process can livelock Fast
  # DDS's asynchronous writer thread: README); without permission, the default scheduler.
  rt_domain=$(( (domain + 1) % 233 ))
  if chrt -f 70 true 2>/dev/null; then
    chrt -f 70 "$bin/clearance_transport_echo" "$qos" "$rt_domain" 2>/dev/null &
  else
    "$bin/clearance_transport_echo" "$qos" "$rt_domain" 2>/dev/null &
  fi
  echo_pid=$!
  "$bin/clearance_dds_round_trip" "$qos" "$rt_domain" "$rate" "$seconds" -1 80 | grep -v '^{'
  kill "$echo_pid"
  wait "$echo_pid" 2>/dev/null || true
  echo_pid=
done

if command -v cyclictest > /dev/null; then
  python3 - "$seconds" <<'PY'
import subprocess, sys
secs = sys.argv[1]
out = subprocess.run(["cyclictest", "-m", "-t1", "-a0", "-p90", "-i5000", f"-D{secs}", "-q",
                      "-h20000"], capture_output=True, text=True).stdout
hist, total = {}, 0
for line in out.splitlines():
    parts = line.split()
    if line.startswith("#") or len(parts) < 2 or not parts[0].isdigit():
        continue
    hist[int(parts[0])] = int(parts[1]); total += int(parts[1])
def q(f):
    acc = 0
    for us in sorted(hist):
        acc += hist[us]
        if acc >= f * total:
            return us
    return max(hist)
mx = max((u for u in hist if hist[u]), default=0)
print(f"platform (cyclictest, idle, SCHED_FIFO 90, 200 Hz timer, {secs} s): wakeup latency "
      f"median {q(0.5)} us, p99 {q(0.99)} us, p99.9 {q(0.999)} us, max {mx} us")
PY
else
  echo "platform baseline: cyclictest not installed (apt install rt-tests)"
fi
