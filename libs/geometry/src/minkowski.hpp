#pragma once
// Private to gjk.cpp and epa.cpp: the Minkowski difference of two cores and the GJK/EPA stages.
// Everything here is in the frame of shape a, metres.

#include <Eigen/Core>
#include <array>

#include "clearance/geometry/convex_shape.hpp"
#include "clearance/geometry/distance.hpp"

namespace clearance::geometry::detail {

/// A point of the Minkowski difference with the two support points it came from.
struct SupportVertex {
  Eigen::Vector3d w;        ///< a - b
  Eigen::Vector3d a;        ///< on a's core
  Eigen::Vector3d b;        ///< on b's core
  Eigen::Vector3d b_local;  ///< the same point in b's frame (for the cache)
};

/// Up to four support vertices and, after reduction, the barycentric coordinates of the point of
/// their hull closest to the origin.
struct Simplex {
  std::array<SupportVertex, 4> vertex;
  std::array<double, 4> lambda;
  int size = 0;
};

/// The Minkowski difference A - B of the cores, in a's frame: b's core is placed by
/// (rotation_ab, translation_ab), b's frame to a's.
class CoreDifference {
 public:
  CoreDifference(const ConvexShape& a, const ConvexShape& b, const Eigen::Matrix3d& rotation_ab,
                 const Eigen::Vector3d& translation_ab, SupportHint& hint_a, SupportHint& hint_b)
      : a_(a),
        b_(b),
        rotation_ab_(rotation_ab),
        translation_ab_(translation_ab),
        hint_a_(hint_a),
        hint_b_(hint_b) {}

  /// Support point of A - B in the unit direction `direction`: s_A(d) - s_B(-d).
  void support(const Eigen::Vector3d& direction, SupportVertex& out) {
    out.a = a_.coreSupport(direction, hint_a_);
    const Eigen::Vector3d direction_b = -(rotation_ab_.transpose() * direction);
    out.b_local = b_.coreSupport(direction_b, hint_b_);
    out.b = rotation_ab_ * out.b_local + translation_ab_;
    out.w = out.a - out.b;
  }

  /// GJK's patch-pair certificate (gjk.cpp), from the patches of the last support `last` (the
  /// hints). When both cores are sphere patches there (ConvexShape::coreCentreCircle), the normal
  /// n = (c_a - c_b)/|c_a - c_b| along their facing centres of curvature (two tori's by Newton's
  /// method) realises the distance of the two patches. If -n lies in a's patch region and n in
  /// b's (ConvexShape::coreSupportOnHintPatch), the supports there are those patches' points, so
  /// n·(p_a - p_b) is a true lower bound of the core distance and |p_a - p_b| an upper one. True,
  /// with `out` the vertex (p_a, p_b), when that duality gap meets GJK's stopping rule with the
  /// cores apart. Touches only the two patches the last support loaded.
  bool patchPairCertificate(const SupportVertex& last, const DistanceSettings& settings,
                            SupportVertex& out) const;

  /// The vertex of a's core point `a` (a's frame) and b's core point `b_local` (b's frame).
  void place(const Eigen::Vector3d& a, const Eigen::Vector3d& b_local, SupportVertex& out) const {
    out.a = a;
    out.b_local = b_local;
    out.b = rotation_ab_ * b_local + translation_ab_;
    out.w = out.a - out.b;
  }

 private:
  const ConvexShape& a_;
  const ConvexShape& b_;
  const Eigen::Matrix3d& rotation_ab_;
  const Eigen::Vector3d& translation_ab_;
  SupportHint& hint_a_;
  SupportHint& hint_b_;
};

struct GjkOutcome {
  enum class Kind {
    Separated,     ///< converged, cores apart
    Overlap,       ///< cores overlap or touch: hand the simplex to EPA
    IterationCap,  ///< best estimate
    EarlyExit,     ///< lower_bound exceeds the early-exit distance (margins included)
  };
  Kind kind = Kind::Separated;
  Simplex simplex;           ///< reduced: its closest point to the origin is `closest`
  Eigen::Vector3d closest;   ///< closest point of A - B found (upper bound of core distance)
  double lower_bound = 0.0;  ///< of the core distance, for EarlyExit
  int iterations = 0;        ///< support queries
};

/// GJK from the cached simplex if there is one, else from the search direction -initial_normal
/// (unit, from b toward a).
GjkOutcome runGjk(CoreDifference& difference, const DistanceCache& cache,
                  const Eigen::Vector3d& initial_normal, double margin_sum,
                  const DistanceSettings& settings);

/// Witness points of the simplex's closest point (barycentric combination of the supports).
void witnessPoints(const Simplex& simplex, Eigen::Vector3d& point_a, Eigen::Vector3d& point_b);

struct EpaOutcome {
  DistanceStatus status = DistanceStatus::DeepPenetration;
  double depth = 0.0;                                 ///< >= 0, core penetration depth
  Eigen::Vector3d normal = Eigen::Vector3d::UnitX();  ///< unit, from b toward a
  Eigen::Vector3d point_a = Eigen::Vector3d::Zero();  ///< on a's core
  Eigen::Vector3d point_b = Eigen::Vector3d::Zero();  ///< on b's core
  int iterations = 0;
  /// The vertices the witnesses combine (the nearest face's, or GJK's simplex when touching),
  /// to warm-start the next query.
  Simplex support;
};

/// Penetration depth of the cores, seeded with GJK's final simplex (which holds the origin or
/// lies within touching_tolerance of it). `warm_outward`, when not zero, is a unit guess of the
/// outward normal of A - B at the nearest boundary point (the last query's): supports around it
/// are added before the main loop (epa.cpp, kSeedTilt). The answer is EPA's either way.
EpaOutcome runEpa(CoreDifference& difference, const Simplex& gjk_simplex,
                  const DistanceSettings& settings,
                  const Eigen::Vector3d& warm_outward = Eigen::Vector3d::Zero());

}  // namespace clearance::geometry::detail
