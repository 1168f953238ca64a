#include "clearance/proximity/pair_set.hpp"

#include <fnmatch.h>
#include <tinyxml2.h>

#include <algorithm>
#include <map>
#include <numeric>
#include <set>
#include <sstream>

#include "clearance/geometry/distance.hpp"
#include "clearance/model/kinematics.hpp"
#include "clearance/proximity/error.hpp"

namespace clearance::proximity {
namespace {

int findRoot(std::vector<int>& parent, int x) {
  while (parent[x] != x)
    x = parent[x] = parent[parent[x]];
  return x;
}

std::string pairName(const std::vector<CollisionBody>& bodies, int a, int b) {
  return bodies[a].link + " / " + bodies[b].link;
}

/// disable_collisions of an SRDF, as (link1, link2) -> reason.
std::map<std::pair<std::string, std::string>, std::string> readSrdf(const std::string& path) {
  tinyxml2::XMLDocument doc;
  if (doc.LoadFile(path.c_str()) != tinyxml2::XML_SUCCESS)
    throw ConfigError("SRDF '" + path + "': " +
                      (doc.ErrorID() == tinyxml2::XML_ERROR_FILE_NOT_FOUND
                           ? "no such file"
                           : std::string("malformed XML: ") + doc.ErrorStr()));
  const auto* robot = doc.FirstChildElement("robot");
  if (!robot) throw ConfigError("SRDF '" + path + "': no <robot> element");
  std::map<std::pair<std::string, std::string>, std::string> out;
  for (auto* e = robot->FirstChildElement("disable_collisions"); e;
       e = e->NextSiblingElement("disable_collisions")) {
    const char* l1 = e->Attribute("link1");
    const char* l2 = e->Attribute("link2");
    if (!l1 || !l2)
      throw ConfigError("SRDF '" + path + "' line " + std::to_string(e->GetLineNum()) +
                        ": disable_collisions needs link1 and link2");
    const char* reason = e->Attribute("reason");
    const std::string why =
        std::string("SRDF disable_collisions") + (reason ? std::string(" (") + reason + ")" : "");
    out[std::minmax(std::string(l1), std::string(l2))] = why;
  }
  return out;
}

}  // namespace

std::vector<BodyRelation> bodyRelations(const model::Model& model,
                                        const std::vector<CollisionBody>& bodies) {
  const int nl = model.nlinks();
  // Rigid groups: links joined by fixed joints.
  std::vector<int> parent(nl);
  std::iota(parent.begin(), parent.end(), 0);
  for (int i = 1; i < nl; ++i)
    if (model.joints[i].type == model::JointType::Fixed)
      parent[findRoot(parent, i)] = findRoot(parent, model.joints[i].parent_link);
  std::vector<bool> has_geometry(nl, false);
  for (const auto& b : bodies)
    has_geometry[findRoot(parent, b.link_index)] = true;

  // Graph of rigid groups through moving joints; groups without geometry are contracted (their
  // neighbours become adjacent to each other), as MoveIt's default collision matrix does.
  std::vector<std::set<int>> adjacent(nl);
  for (int i = 1; i < nl; ++i) {
    const int a = findRoot(parent, i), b = findRoot(parent, model.joints[i].parent_link);
    if (a != b) {
      adjacent[a].insert(b);
      adjacent[b].insert(a);
    }
  }
  for (int g = 0; g < nl; ++g) {
    if (findRoot(parent, g) != g || has_geometry[g]) continue;
    const std::vector<int> around(adjacent[g].begin(), adjacent[g].end());
    for (size_t i = 0; i < around.size(); ++i) {
      adjacent[around[i]].erase(g);
      for (size_t j = i + 1; j < around.size(); ++j) {
        adjacent[around[i]].insert(around[j]);
        adjacent[around[j]].insert(around[i]);
      }
    }
    adjacent[g].clear();
  }

  const int n = static_cast<int>(bodies.size());
  std::vector<BodyRelation> out(static_cast<size_t>(n) * n, BodyRelation::Separate);
  for (int a = 0; a < n; ++a) {
    for (int b = 0; b < n; ++b) {
      const int ga = findRoot(parent, bodies[a].link_index),
                gb = findRoot(parent, bodies[b].link_index);
      BodyRelation r = BodyRelation::Separate;
      if (ga == gb)
        r = BodyRelation::SameRigidBody;
      else if (adjacent[ga].count(gb))
        r = BodyRelation::Adjacent;
      out[static_cast<size_t>(a) * n + b] = r;
    }
  }
  return out;
}

std::vector<int> matchBodies(const std::string& pattern, const std::vector<CollisionBody>& bodies,
                             const PairsConfig& pairs, const std::string& key) {
  std::vector<std::string> globs{pattern};
  if (auto it = pairs.groups.find(pattern); it != pairs.groups.end()) globs = it->second;
  std::vector<int> out;
  for (const auto& glob : globs) {
    bool any = false;
    for (int i = 0; i < static_cast<int>(bodies.size()); ++i) {
      if (fnmatch(glob.c_str(), bodies[i].link.c_str(), 0) == 0) {
        out.push_back(i);
        any = true;
      }
    }
    if (!any)
      throw ConfigError(
          key + ": '" + glob + "'" + (glob != pattern ? " (in group '" + pattern + "')" : "") +
          " matches no body; expected a link with collision geometry, a glob or a group name");
  }
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

PairSet buildPairSet(const model::Model& model, const std::vector<CollisionBody>& bodies,
                     const ProximityConfig& config) {
  const PairsConfig& pc = config.pairs;
  const int n = static_cast<int>(bodies.size());
  const std::vector<BodyRelation> relation = bodyRelations(model, bodies);

  // Candidates in a deterministic order: (a, b), a < b.
  std::vector<std::pair<int, int>> candidates;
  std::map<std::pair<int, int>, std::string> excluded;
  auto patternPairs = [&](const PairPattern& p, const std::string& key) {
    std::set<std::pair<int, int>> out;
    for (int a : matchBodies(p.first, bodies, pc, key))
      for (int b : matchBodies(p.second, bodies, pc, key))
        if (a != b) out.insert(std::minmax(a, b));
    return out;
  };

  std::set<std::pair<int, int>> chosen;
  if (pc.mode == PairsConfig::Mode::Explicit) {
    for (const auto& p : pc.include) {
      const auto s = patternPairs(p, "proximity.pairs.include");
      chosen.insert(s.begin(), s.end());
    }
    // Every other candidate is reported too, so that a missing pair always has a reason.
    for (int a = 0; a < n; ++a)
      for (int b = a + 1; b < n; ++b)
        if (!chosen.count({a, b})) excluded[{a, b}] = "not in proximity.pairs.include";
  } else {
    for (int a = 0; a < n; ++a)
      for (int b = a + 1; b < n; ++b)
        chosen.insert({a, b});
  }
  for (const auto& [a, b] : chosen) {
    const BodyRelation r = relation[static_cast<size_t>(a) * n + b];
    if (r == BodyRelation::SameRigidBody)
      excluded[{a, b}] = "same rigid body (fixed joints only)";
    else if (r == BodyRelation::Adjacent)
      excluded[{a, b}] = "adjacent (one joint between them; joint limits cover it)";
    else
      candidates.emplace_back(a, b);
  }
  for (const auto& p : pc.exclude) {
    for (const auto& ab : patternPairs(p, "proximity.pairs.exclude")) {
      if (!chosen.count(ab) || excluded.count(ab)) continue;
      excluded[ab] = "excluded by proximity.pairs.exclude [" + p.first + ", " + p.second + "]";
    }
  }
  if (pc.mode == PairsConfig::Mode::Srdf) {
    const auto srdf = readSrdf(pc.srdf);
    for (const auto& [a, b] : candidates) {
      if (excluded.count({a, b})) continue;
      auto it = srdf.find(std::minmax(bodies[a].link, bodies[b].link));
      if (it != srdf.end()) excluded[{a, b}] = it->second;
    }
  }
  if (pc.mode == PairsConfig::Mode::Automatic) {
    // Sample random configurations within the limits (seeded: the same set every run) and drop
    // the pairs never within the monitoring distance and the pairs in contact in every sample.
    std::vector<std::pair<int, int>> open;
    for (const auto& ab : candidates)
      if (!excluded.count(ab)) open.push_back(ab);
    std::vector<double> closest(open.size(), std::numeric_limits<double>::infinity());
    std::vector<int> in_contact(open.size(), 0);
    std::vector<geometry::DistanceCache> caches(open.size());
    model::Data data(model);
    std::vector<Eigen::Isometry3d> pose(bodies.size());
    for (int s = 0; s < pc.samples; ++s) {
      const Eigen::VectorXd q =
          model::randomConfiguration(model, pc.seed * 100003u + static_cast<unsigned>(s));
      model::forwardKinematics(model, data, q);
      for (int i = 0; i < n; ++i) {
        pose[i].setIdentity();
        pose[i].linear() = data.link_rotation[bodies[i].link_index];
        pose[i].translation() = data.link_position[bodies[i].link_index];
      }
      for (size_t k = 0; k < open.size(); ++k) {
        const auto [a, b] = open[k];
        const auto r = geometry::computeDistance(*bodies[a].volume, pose[a], *bodies[b].volume,
                                                 pose[b], caches[k]);
        closest[k] = std::min(closest[k], r.distance);
        in_contact[k] += r.distance <= 0.0 ? 1 : 0;
      }
    }
    for (size_t k = 0; k < open.size(); ++k) {
      std::ostringstream why;
      if (in_contact[k] == pc.samples) {
        why << "in contact in all " << pc.samples << " sampled configurations";
        excluded[open[k]] = why.str();
      } else if (closest[k] > config.monitoring_distance) {
        why << "never within the monitoring distance (" << config.monitoring_distance << " m) in "
            << pc.samples << " sampled configurations (closest " << closest[k] << " m)";
        excluded[open[k]] = why.str();
      }
    }
  }

  // Activation overrides, later entries winning, matched once.
  std::map<std::pair<int, int>, double> activation;
  for (const auto& [pattern, distance] : pc.activation_overrides)
    for (const auto& ab : patternPairs(pattern, "proximity.pairs.activation"))
      activation[ab] = distance;

  PairSet set;
  for (const auto& [a, b] : candidates) {
    if (excluded.count({a, b})) continue;
    BodyPair p{a, b, config.activation_distance};
    if (auto it = activation.find({a, b}); it != activation.end())
      p.activation_distance = it->second;
    if (p.activation_distance > config.monitoring_distance)
      throw ConfigError("pair " + pairName(bodies, a, b) +
                        ": activation distance above monitoring_distance");
    set.pairs.push_back(p);
  }
  for (const auto& [ab, reason] : excluded)
    set.excluded.push_back({ab.first, ab.second, reason});
  return set;
}

}  // namespace clearance::proximity
