#pragma once
// Obstacle shapes for the distance queries (distance.hpp): sphere, capsule, box and convex
// polytope. Each one is a core plus a margin (convex_shape.hpp): the support functions below are
// those of the cores, all in the shape's own frame, metres.
//
// Shapes are immutable after construction; the warm-start state of a support query lives in the
// caller's SupportHint, so one shape can serve many pairs and threads at once.

#include <Eigen/Core>
#include <array>
#include <vector>

#include "clearance/geometry/convex_hull.hpp"
#include "clearance/geometry/convex_shape.hpp"

namespace clearance::geometry {

/// A ball of radius `radius` centred on the origin: core = the origin, margin = radius.
class Sphere final : public ConvexShape {
 public:
  /// Throws GeometryError unless `radius` is positive and finite.
  explicit Sphere(double radius);

  double radius() const { return radius_; }

  Eigen::Vector3d coreSupport(const Eigen::Vector3d& direction, SupportHint& hint) const override;
  /// The core is the centre point itself.
  bool coreCentreCircle(const SupportHint& hint, CentreCircle& circle) const override;
  bool coreSupportOnHintPatch(const Eigen::Vector3d& direction, const SupportHint& hint,
                              Eigen::Vector3d& support) const override;
  double margin() const override { return radius_; }
  BoundingSphere boundingSphere() const override;

 private:
  double radius_;
};

/// The set of points within `radius` of the segment from (0,0,-length/2) to (0,0,+length/2):
/// core = that segment, margin = radius. `length` is the segment's (the cylinder part's) length.
class Capsule final : public ConvexShape {
 public:
  /// Throws GeometryError unless `radius` and `length` are positive and finite.
  Capsule(double radius, double length);

  double radius() const { return radius_; }
  double length() const { return 2.0 * half_length_; }

  Eigen::Vector3d coreSupport(const Eigen::Vector3d& direction, SupportHint& hint) const override;
  double margin() const override { return radius_; }
  BoundingSphere boundingSphere() const override;

 private:
  double radius_;
  double half_length_;
};

/// An axis-aligned box centred on the origin with full side lengths `sizes` (x, y, z); margin 0.
class Box final : public ConvexShape {
 public:
  /// Throws GeometryError unless every size is positive and finite.
  explicit Box(const Eigen::Vector3d& sizes);
  Box(double size_x, double size_y, double size_z) : Box(Eigen::Vector3d(size_x, size_y, size_z)) {}

  Eigen::Vector3d sizes() const { return 2.0 * half_sizes_; }

  Eigen::Vector3d coreSupport(const Eigen::Vector3d& direction, SupportHint& hint) const override;
  double margin() const override { return 0.0; }
  BoundingSphere boundingSphere() const override;

 private:
  Eigen::Vector3d half_sizes_;
};

/// A convex polytope given by its vertices and their adjacency (the edge graph), optionally
/// grown by a margin (a "rounded" polytope). The support function climbs the edge graph from the
/// hinted vertex (on a convex polytope a vertex with no better neighbour is a global maximum), so
/// along a smooth motion it visits a handful of vertices; when there is no hint or the climb takes
/// more than `kMaxClimbSteps` steps it falls back to a scan over all vertices.
class ConvexPolytope final : public ConvexShape {
 public:
  /// The hull of `points` (computeConvexHull: interior points dropped), grown by `margin` (m).
  /// Throws GeometryError for invalid points, a qhull failure or an invalid margin.
  static ConvexPolytope fromPoints(const std::vector<Eigen::Vector3d>& points, double margin = 0.0);

  /// From a triangulated hull (convex_hull.hpp).
  explicit ConvexPolytope(const ConvexHull& hull, double margin = 0.0);

  /// From points and a triangulation of their convex hull (for example the facets of a qhull
  /// file); the adjacency comes from the triangles' edges and points no triangle uses are dropped.
  /// An empty triangle list means "no adjacency known": every support query scans all vertices.
  /// The caller guarantees convexity (it is not checked). Throws GeometryError for an empty or
  /// non-finite point set, a triangle index out of range or an invalid margin.
  ConvexPolytope(const std::vector<Eigen::Vector3d>& points,
                 const std::vector<std::array<int, 3>>& triangles, double margin = 0.0);

  const std::vector<Eigen::Vector3d>& vertices() const { return vertices_; }
  /// Number of neighbours of vertex `index` and the first of them (indices into vertices()).
  int neighbourCount(int index) const {
    return neighbour_offsets_[index + 1] - neighbour_offsets_[index];
  }
  const int* neighbours(int index) const { return neighbours_.data() + neighbour_offsets_[index]; }

  /// `hint.feature` is the index of the vertex returned last (or -1).
  Eigen::Vector3d coreSupport(const Eigen::Vector3d& direction, SupportHint& hint) const override;
  double margin() const override { return margin_; }
  BoundingSphere boundingSphere() const override { return bounding_sphere_; }

  /// Hill-climbing steps before a support query gives up the climb and scans every vertex.
  static constexpr int kMaxClimbSteps = 64;
  /// Below this many vertices a scan is as fast as a climb and is always used.
  static constexpr int kScanBelowVertexCount = 12;

 private:
  ConvexPolytope() = default;
  void build(const std::vector<Eigen::Vector3d>& points,
             const std::vector<std::array<int, 3>>& triangles, double margin);
  int scanSupport(const Eigen::Vector3d& direction) const;

  std::vector<Eigen::Vector3d> vertices_;
  std::vector<int> neighbour_offsets_;  ///< CSR: neighbours of i are [offsets[i], offsets[i+1])
  std::vector<int> neighbours_;
  double margin_ = 0.0;
  BoundingSphere bounding_sphere_;
};

}  // namespace clearance::geometry
