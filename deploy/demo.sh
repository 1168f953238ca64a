#!/usr/bin/env bash
# The demo: on a fresh Debian 12 machine, installs what is missing, builds Clearance, and runs it
# on the default humanoid (config/robots/humanoid, no outside files): the model, its STP-BV
# collision bodies and pair set, and a short joint trajectory through the proximity engine.
# Prints a summary and writes it as JSON (build/demo-summary.json).
#
# The four DDS services of DESIGN.md (robot-state, proximity, controller, sequencer) arrive with
# later work; this script will then launch them from config/deployments/humanoid.yaml.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build=${BUILD_DIR:-$root/build-demo}
config=${1:-$root/config/deployments/humanoid.yaml}

step() { printf '\n== %s\n' "$*"; }

step "dependencies"
"$root/deploy/install-deps.sh" --runtime-only

step "build (Release, -j2)"
cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=Release -DCLEARANCE_BUILD_TESTS=OFF \
  -DCLEARANCE_BUILD_BENCHMARKS=OFF >/dev/null
cmake --build "$build" -j 2 --target clearance | grep -E "Built target clearance$|error" || true
cli="$build/services/cli/clearance"

urdf=$(python3 - "$config" <<'PY' 2>/dev/null || true
import sys, re, os
text = open(sys.argv[1]).read()
m = re.search(r'^\s*urdf:\s*(\S+)', text, re.M)
print(os.path.normpath(os.path.join(os.path.dirname(sys.argv[1]), m.group(1))) if m else "")
PY
)
[[ -n "$urdf" ]] || urdf="$root/config/robots/humanoid/humanoid.urdf"

step "model: $urdf"
model_json=$("$cli" model --urdf "$urdf" --floating-base --json)

step "collision bodies and pairs: $config"
pairs_json=$("$cli" pairs --config "$config" --json)

step "proximity at the reference posture"
proximity_json=$("$cli" proximity --config "$config" --json)

python3 - "$build/demo-summary.json" <<PY
import json, sys
model = json.loads('''$model_json''')
pairs = json.loads('''$pairs_json''')
prox = json.loads('''$proximity_json''')
exact = [p for p in prox["pairs"] if p["exact"]]
closest = min(exact, key=lambda p: p["distance"]) if exact else None
summary = {
    "robot": model["name"], "nq": model["nq"], "nv": model["nv"],
    "actuated_joints": sum(1 for j in model["joints"] if j["q_index"] is not None),
    "bodies": len(model["bodies"]), "pairs_checked": pairs["count"],
    "pairs_excluded": pairs["excluded_count"],
    "stpbv_build": pairs["build"],
    "in_contact_at_reference": pairs["in_contact_at_reference"],
    "exact_queries": prox["exact_queries"], "culled_pairs": prox["culled_pairs"],
    "min_distance_m": prox["min_distance"],
    "closest_pair": None if closest is None else [closest["a"], closest["b"], closest["distance"]],
}
json.dump(summary, open(sys.argv[1], "w"), indent=2)
print(f"robot {summary['robot']}: nq {summary['nq']}, nv {summary['nv']}, "
      f"{summary['actuated_joints']} actuated joints, {summary['bodies']} bodies")
print(f"pairs: {summary['pairs_checked']} checked, {summary['pairs_excluded']} excluded "
      f"(STP-BVs: {pairs['build']['built']} built, {pairs['build']['from_cache']} from cache, "
      f"{pairs['build']['seconds']:.3f} s)")
print(f"reference posture: {prox['exact_queries']} exact queries, {prox['culled_pairs']} culled, "
      f"min distance {prox['min_distance']:.4f} m" + (f" ({closest['a']} / {closest['b']})" if closest else ""))
print(f"summary written to {sys.argv[1]}")
PY
