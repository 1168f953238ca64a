#!/usr/bin/env bash
# Runs every scenario on the default humanoid (and on JVRC-1 when ../shared is there) and
# writes each run's summary, time series and figures to build/figures/<scenario>-<robot>/.
set -uo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
cli=${CLEARANCE_CLI:-$root/build/bin/clearance}
[[ -x "$cli" ]] || { echo "figures: build first (tests/run.sh or cmake --build build)"; exit 2; }
robots=(humanoid)
shared=${CLEARANCE_SHARED:-$root/../shared}
[[ -d "$shared/models/jvrc1" ]] && robots+=(jvrc1)
for robot in "${robots[@]}"; do
  for scenario in "$root"/config/scenarios/*.yaml; do
    name=$(basename "$scenario" .yaml)
    out="$root/build/figures/$name-$robot"
    "$cli" sim --quiet --config "$root/config/deployments/$robot.yaml" --scenario "$scenario" \
      --out "$out" > /dev/null
    echo "figures: $name on $robot: exit $? -> $out"
  done
done
