#pragma once
// The one interface GJK needs: a convex set given by the support function of its core and a
// margin, i.e. shape = core ⊕ ball(margin). Spheres (a point grown by its radius), capsules (a
// segment grown by its radius) and STP-BVs (a ball polytope grown by r, METHOD.md §1) use the
// margin; boxes and polytopes have margin 0. GJK runs on the cores, so the signed distance of two
// shapes is the core distance minus both margins: exact also in overlaps shallower than the
// margins, with witness points and a normal that stay continuous through contact.

#include <Eigen/Core>

namespace clearance::geometry {

/// Warm-start state a shape may use between support queries (for an STP-BV, the last patch; for
/// a polytope, the last vertex). Owned by the caller, one per shape side of a pair, so that shapes
/// stay immutable and can be shared by many pairs and threads. -1 means "no hint".
struct SupportHint {
  int feature = -1;
};

/// A sphere that contains the shape (margin included), in the shape's frame. For broad phases.
struct BoundingSphere {
  Eigen::Vector3d center = Eigen::Vector3d::Zero();
  double radius = 0.0;
};

/// Where the centres of curvature of a core patch lie (ConvexShape::coreCentreCircle), in the
/// shape's frame: the circle of centre `centre`, unit normal `axis` and radius `radius` (m); a
/// single point when the radius is 0.
struct CentreCircle {
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();
  double radius = 0.0;
};

/// The centre of curvature of `circle`'s patch that faces the point `toward`. For a torus (an
/// STP-BV edge, METHOD.md §1) the support in direction v lies on the generating sphere centred
/// at the circle point opposite v's part across the axis, so at the optimum, where v points from
/// that centre to `toward`, it is the circle point farthest from `toward`.
inline Eigen::Vector3d facingCentre(const CentreCircle& circle, const Eigen::Vector3d& toward) {
  if (circle.radius == 0.0) return circle.centre;
  const Eigen::Vector3d offset = toward - circle.centre;
  const Eigen::Vector3d across = offset - circle.axis * circle.axis.dot(offset);
  const double across_norm = across.norm();
  if (!(across_norm > 0.0)) return circle.centre;
  return circle.centre - (circle.radius / across_norm) * across;
}

class ConvexShape {
 public:
  virtual ~ConvexShape() = default;

  /// Support point of the core in direction `direction` (unit norm, shape frame): a point of the
  /// core maximising direction·x. Must not allocate or throw. Ties may be broken arbitrarily.
  virtual Eigen::Vector3d coreSupport(const Eigen::Vector3d& direction,
                                      SupportHint& hint) const = 0;

  /// Radius (m) of the ball the core is grown by; >= 0.
  virtual double margin() const = 0;

  /// A sphere containing the whole shape, margin included.
  virtual BoundingSphere boundingSphere() const = 0;

  /// The circle on which the centres of curvature of the core patch that `hint` names (the last
  /// support's) lie: radius 0 for a sphere patch or a point (the fixed centre), a torus's circle of
  /// centres otherwise (facingCentre picks the one facing a point). Returns false for shapes
  /// without centres (the default). Must not allocate or throw.
  virtual bool coreCentreCircle(const SupportHint& hint, CentreCircle& circle) const {
    (void)hint;
    (void)circle;
    return false;
  }

  /// The core support in `direction` computed on the patch that `hint` names, without a search,
  /// when `direction` lies in that patch's region (so the result is the true support); false
  /// otherwise, and for shapes without patches (the default). GJK's patch-pair certificate uses
  /// it (gjk.cpp): it must cost a few dot products, touching no other patch. Must not allocate or
  /// throw.
  virtual bool coreSupportOnHintPatch(const Eigen::Vector3d& direction, const SupportHint& hint,
                                      Eigen::Vector3d& support) const {
    (void)direction;
    (void)hint;
    (void)support;
    return false;
  }

  /// Support point of the whole shape (core + margin * direction).
  Eigen::Vector3d support(const Eigen::Vector3d& direction, SupportHint& hint) const {
    return coreSupport(direction, hint) + margin() * direction;
  }

 protected:
  ConvexShape() = default;
  ConvexShape(const ConvexShape&) = default;
  ConvexShape& operator=(const ConvexShape&) = default;
};

}  // namespace clearance::geometry
