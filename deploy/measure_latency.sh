#!/usr/bin/env bash
# Latency of the distributed loop, measured where DESIGN.md says: robot-state's receive time of
# the command that answers state k minus its send time of state k (one clock). Runs the four
# services for 60 s standing (feet, CoM, collision, posture) at 200 Hz and at 1 kHz and prints
# median, p99 and max, deadline misses, the proximity lag and robot-state's period jitter.
#   deploy/measure_latency.sh [SECONDS] [--domain N]
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
bin=${BUILD_DIR:-$root/build}/bin
seconds=${1:-60}
shift || true
deployments=$root/config/deployments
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
for rate in 200 1000; do
  # A copy beside the original, so that its relative paths still resolve; removed at the end.
  copy=$deployments/.measure-$rate.yaml
  sed "s/^  rate_hz: .*/  rate_hz: $rate/" "$deployments/humanoid.yaml" > "$copy"
  out=$(mktemp -d)
  "$bin/clearance" launch --config "$copy" --scenario "$scenario" --record "$out" "$@" > /dev/null
  python3 - "$out/summary.json" "$rate" <<'PY'
import json, sys
d = json.load(open(sys.argv[1])); rate = sys.argv[2]
l = d["latency_us"]
print(f"{rate} Hz: latency median {l.get('median', 0):.0f} us, p99 {l.get('p99', 0):.0f} us, "
      f"max {l.get('max', 0):.0f} us over {l.get('samples', 0)} commands; deadline misses "
      f"{d['deadline_misses']}; proximity lag {d['proximity_lag_histogram']}; "
      f"coasted states {d.get('coasted_states', 0)}")
PY
  rm -f "$copy"
  rm -rf "$out"
done
rm -f "$scenario"
