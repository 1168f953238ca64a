// clearance pairs --config FILE --json
//   The pair set of a deployment: checked pairs, every excluded candidate with the reason, and
//   the pairs in contact in the reference posture.
// clearance proximity --config FILE [--q "v1,v2,..."] --json
//   One proximity cycle at q (default: the reference posture): every pair's signed distance,
//   witness points, normal and gradient dδ/dq.

#include <iostream>

#include "clearance/model/kinematics.hpp"
#include "clearance/proximity/proximity_setup.hpp"
#include "robot_args.hpp"

namespace clearance::cli {
namespace {

nlohmann::json vectorJson(const Eigen::VectorXd& v) {
  nlohmann::json out = nlohmann::json::array();
  for (int i = 0; i < v.size(); ++i)
    out.push_back(v[i]);
  return out;
}

struct Cycle {
  proximity::ProximitySetup setup;
  std::unique_ptr<model::Data> kinematics;
  std::unique_ptr<proximity::ProximityData> data;
};

Cycle runCycle(const std::string& config_path, const std::optional<std::string>& q_text) {
  Cycle c{proximity::buildProximitySetup(clearance::config::loadDeploymentConfig(config_path)),
          nullptr, nullptr};
  const model::Model& m = c.setup.robot.model;
  Eigen::VectorXd q = c.setup.referenceConfiguration();
  if (q_text) {
    const std::vector<double> values = parseNumberList(*q_text, "--q");
    q = Eigen::Map<const Eigen::VectorXd>(values.data(), static_cast<Eigen::Index>(values.size()));
  }
  model::checkConfiguration(m, q, "--q");
  c.kinematics = std::make_unique<model::Data>(m);
  c.data = std::make_unique<proximity::ProximityData>(*c.setup.proximity);
  model::forwardKinematics(m, *c.kinematics, q);
  proximity::computeProximity(*c.setup.proximity, m, *c.kinematics, *c.setup.obstacles, *c.data);
  return c;
}

nlohmann::json resultJson(const proximity::ProximityModel& pm,
                          const proximity::ObstacleSet& obstacles, const proximity::PairResult& r) {
  nlohmann::json e;
  e["a"] = pm.bodies()[r.body_a].link;
  e["b"] = r.obstacle >= 0 ? obstacles.slot(r.obstacle)->name : pm.bodies()[r.body_b].link;
  if (r.obstacle >= 0) e["obstacle"] = true;
  e["distance"] = r.distance;
  e["exact"] = r.exact;
  e["activation_distance"] = r.activation_distance;
  // A culled pair is far: its distance is a lower bound and it has no witness points.
  e["point_a"] = r.exact ? toJson(r.point_a) : nlohmann::json(nullptr);
  e["point_b"] = r.exact ? toJson(r.point_b) : nlohmann::json(nullptr);
  e["normal"] = r.exact ? toJson(r.normal) : nlohmann::json(nullptr);
  e["gradient"] = vectorJson(r.gradient);
  e["status"] = r.exact ? geometry::toString(r.status) : "far";
  return e;
}

int runPairs(const std::vector<std::string>& argv) {
  const Args args(argv, {"json"}, {"config"});
  const Cycle c = runCycle(args.require("config"), std::nullopt);
  const auto& pm = *c.setup.proximity;
  const auto& bodies = pm.bodies();
  nlohmann::json out;
  nlohmann::json jb = nlohmann::json::array();
  for (const auto& b : bodies)
    jb.push_back({{"link", b.link},
                  {"r", b.radii.r},
                  {"R", b.radii.R},
                  {"from_cache", b.from_cache},
                  {"note", b.note}});
  out["bodies"] = jb;
  nlohmann::json pairs = nlohmann::json::array();
  nlohmann::json contact = nlohmann::json::array();
  for (size_t k = 0; k < pm.pairs().pairs.size(); ++k) {
    const auto& p = pm.pairs().pairs[k];
    pairs.push_back({{"a", bodies[p.a].link},
                     {"b", bodies[p.b].link},
                     {"activation_distance", p.activation_distance}});
    const auto& r = c.data->self_pairs[k];
    if (r.exact && r.distance <= 0.0)
      contact.push_back(
          {{"a", bodies[p.a].link}, {"b", bodies[p.b].link}, {"distance", r.distance}});
  }
  nlohmann::json excluded = nlohmann::json::array();
  for (const auto& e : pm.pairs().excluded)
    excluded.push_back({{"a", bodies[e.a].link}, {"b", bodies[e.b].link}, {"reason", e.reason}});
  out["pairs"] = pairs;
  out["excluded"] = excluded;
  out["in_contact_at_reference"] = contact;
  out["count"] = pm.pairs().pairs.size();
  out["excluded_count"] = pm.pairs().excluded.size();
  out["build"] = {{"built", c.setup.build_stats.built},
                  {"from_cache", c.setup.build_stats.from_cache},
                  {"seconds", c.setup.build_stats.seconds}};
  std::cout << (args.flag("json") ? out.dump() : out.dump(2)) << "\n";
  return 0;
}

int runProximity(const std::vector<std::string>& argv) {
  const Args args(argv, {"json"}, {"config", "q"});
  const Cycle c = runCycle(args.require("config"), args.get("q"));
  const auto& pm = *c.setup.proximity;
  nlohmann::json out;
  nlohmann::json pairs = nlohmann::json::array();
  for (const auto& r : c.data->self_pairs)
    pairs.push_back(resultJson(pm, *c.setup.obstacles, r));
  for (int k = 0; k < c.data->obstacle_pair_count; ++k)
    pairs.push_back(resultJson(pm, *c.setup.obstacles, c.data->obstacle_pairs[k]));
  out["pairs"] = pairs;
  out["nv"] = pm.nv();
  out["exact_queries"] = c.data->exact_queries;
  out["culled_pairs"] = c.data->culled_pairs;
  out["min_distance"] = c.data->min_distance;
  std::cout << (args.flag("json") ? out.dump() : out.dump(2)) << "\n";
  return 0;
}

}  // namespace

CLEARANCE_CLI_VERB("pairs", "the pair set of a deployment, with the reason for every excluded pair",
                   runPairs);
CLEARANCE_CLI_VERB("proximity",
                   "one proximity cycle: distances, witness points, normals, gradients",
                   runProximity);

}  // namespace clearance::cli
