#pragma once
// The collision bodies of a robot: one STP-BV per link with collision geometry (METHOD.md §1),
// built when the service starts and cached on disk, so that a robot's second start reads them
// back instead of running the ball-hull builder.

#include <memory>
#include <string>
#include <vector>

#include "clearance/geometry/shapes.hpp"
#include "clearance/geometry/stpbv.hpp"
#include "clearance/geometry/stpbv_builder.hpp"
#include "clearance/model/urdf_loader.hpp"
#include "clearance/proximity/config_types.hpp"

namespace clearance::proximity {

struct CollisionBody {
  std::string link;
  int link_index = -1;  ///< in the kinematic model
  Radii radii;          ///< as used (R may have been enlarged for a large body)
  std::shared_ptr<const geometry::StpBv> volume;  ///< in the link frame
  /// What the distance queries use, in the link frame: `volume`, or the hull of the link's
  /// points when proximity.volumes is hull.
  std::shared_ptr<const geometry::ConvexShape> shape;
  geometry::BoundingSphere bound;  ///< link frame, margin included
  bool from_cache = false;
  std::string note;  ///< what the builder reported (R enlarged, dropped vertices, ...)
};

struct BodyBuildStats {
  int built = 0;
  int from_cache = 0;
  double seconds = 0.0;
};

/// Bumped whenever the builder's output for the same input can change, so old cache entries
/// are never read by a newer builder.
inline constexpr const char* kStpBvCacheVersion = "clearance-stpbv-6";

/// The cache key of a body: a 64-bit FNV-1a hash of the points' bytes, the radii and
/// kStpBvCacheVersion, as 16 hex digits.
std::string stpbvCacheKey(const std::vector<Eigen::Vector3d>& points, const Radii& radii);
/// The cache-key suffix of a simplified body (its max_error and max_vertices), 16 hex digits.
std::string simplifyKey(double max_error, int max_vertices);

/// Builds (or reads from `config.cache_dir`) the STP-BV of every body of `robot`, with the global
/// radii and per-link overrides of `config`. Throws ConfigError when an override names a link
/// that has no collision geometry.
std::vector<CollisionBody> buildCollisionBodies(const model::RobotDescription& robot,
                                                const ProximityConfig& config,
                                                BodyBuildStats* stats = nullptr);

}  // namespace clearance::proximity
