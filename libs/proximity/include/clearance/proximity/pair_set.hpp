#pragma once
// Which pairs of bodies the proximity engine checks (METHOD.md §4: the paper's 116 HRP-2 pairs,
// bodies linked by a joint excluded). Every candidate pair that is not checked is kept with the
// reason, so a user can see why a pair they care about is missing.

#include <string>
#include <vector>

#include "clearance/model/urdf_loader.hpp"
#include "clearance/proximity/collision_bodies.hpp"
#include "clearance/proximity/config_types.hpp"

namespace clearance::proximity {

struct BodyPair {
  int a = -1;  ///< index into the body list, a < b
  int b = -1;
  double activation_distance = 0.0;  ///< α of eq. 14 (m)
};

struct ExcludedPair {
  int a = -1;
  int b = -1;
  std::string reason;
};

struct PairSet {
  std::vector<BodyPair> pairs;
  std::vector<ExcludedPair> excluded;
};

/// How two bodies are joined in the tree.
enum class BodyRelation {
  SameRigidBody,  ///< only fixed joints between them
  Adjacent,  ///< one moving joint between them, counting through links without geometry (MoveIt)
  Separate,
};

/// The relation of every pair of bodies: relations[a * n + b].
std::vector<BodyRelation> bodyRelations(const model::Model& model,
                                        const std::vector<CollisionBody>& bodies);

/// Builds the pair set of `config.pairs` (explicit list, SRDF, all, or automatic by sampling;
/// seeded and deterministic). Throws ConfigError for a pattern or group that names no body, or
/// an unreadable SRDF.
PairSet buildPairSet(const model::Model& model, const std::vector<CollisionBody>& bodies,
                     const ProximityConfig& config);

/// Body indices matching a pattern: a group name, a link name, or a glob (`*`, `?`).
std::vector<int> matchBodies(const std::string& pattern, const std::vector<CollisionBody>& bodies,
                             const PairsConfig& pairs, const std::string& key);

}  // namespace clearance::proximity
