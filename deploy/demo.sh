#!/usr/bin/env bash
# The demo: on a fresh Debian 12 machine, installs what is missing, builds Clearance, and runs it
# on the default humanoid (config/robots/humanoid, no outside files) or on the deployment given:
# the model, its STP-BV collision bodies and pair set, and one proximity cycle at the reference
# posture. Prints a summary and writes it as JSON (build-demo/demo-summary.json).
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

out="$build/demo"
mkdir -p "$out"

step "model: $config"
"$cli" model --config "$config" --json >"$out/model.json"

step "collision bodies and pairs"
"$cli" pairs --config "$config" --json >"$out/pairs.json"

step "proximity at the reference posture"
"$cli" proximity --config "$config" --json >"$out/proximity.json"

python3 - "$out" "$build/demo-summary.json" <<'PY'
import json, sys
out, summary_path = sys.argv[1], sys.argv[2]
model = json.load(open(f"{out}/model.json"))
pairs = json.load(open(f"{out}/pairs.json"))
prox = json.load(open(f"{out}/proximity.json"))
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
json.dump(summary, open(summary_path, "w"), indent=2)
print(f"robot {summary['robot']}: nq {summary['nq']}, nv {summary['nv']}, "
      f"{summary['actuated_joints']} actuated joints, {summary['bodies']} bodies")
print(f"pairs: {summary['pairs_checked']} checked, {summary['pairs_excluded']} excluded "
      f"(STP-BVs: {pairs['build']['built']} built, {pairs['build']['from_cache']} from cache, "
      f"{pairs['build']['seconds']:.3f} s)")
print(f"reference posture: {prox['exact_queries']} exact queries, {prox['culled_pairs']} culled, "
      f"min distance {prox['min_distance']:.4f} m" + (f" ({closest['a']} / {closest['b']})" if closest else ""))
print(f"summary written to {summary_path}")
PY
