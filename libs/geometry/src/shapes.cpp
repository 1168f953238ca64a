#include "clearance/geometry/shapes.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>

#include "clearance/geometry/error.hpp"

namespace clearance::geometry {
namespace {

std::string formatNumber(double value) {
  std::ostringstream out;
  out.precision(17);
  out << value;
  return out.str();
}

// Sizes are validated where they enter so that the support functions never see a bad value.
double requirePositive(double value, const char* shape, const char* what) {
  if (!std::isfinite(value) || value <= 0.0)
    throw GeometryError(std::string(shape) + ": " + what + " must be positive and finite, got " +
                        formatNumber(value));
  return value;
}

double requireMargin(double value, const char* shape) {
  if (!std::isfinite(value) || value < 0.0)
    throw GeometryError(std::string(shape) + ": margin must be non-negative and finite, got " +
                        formatNumber(value));
  return value;
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// Sphere

Sphere::Sphere(double radius) : radius_(requirePositive(radius, "sphere", "radius")) {}

Eigen::Vector3d Sphere::coreSupport(const Eigen::Vector3d& /*direction*/,
                                    SupportHint& /*hint*/) const {
  return Eigen::Vector3d::Zero();
}

bool Sphere::coreCentreCircle(const SupportHint& /*hint*/, CentreCircle& circle) const {
  circle = CentreCircle{};
  return true;
}

bool Sphere::coreSupportOnHintPatch(const Eigen::Vector3d& /*direction*/,
                                    const SupportHint& /*hint*/, Eigen::Vector3d& support) const {
  support.setZero();
  return true;
}

BoundingSphere Sphere::boundingSphere() const {
  return {Eigen::Vector3d::Zero(), radius_};
}

// ---------------------------------------------------------------------------------------------
// Capsule

Capsule::Capsule(double radius, double length)
    : radius_(requirePositive(radius, "capsule", "radius")),
      half_length_(0.5 * requirePositive(length, "capsule", "length")) {}

Eigen::Vector3d Capsule::coreSupport(const Eigen::Vector3d& direction, SupportHint& hint) const {
  // Ties (direction ⟂ axis) go to the end used last so that a sliding query does not flicker.
  const bool top = direction.z() > 0.0 || (direction.z() == 0.0 && hint.feature == 1);
  hint.feature = top ? 1 : 0;
  return Eigen::Vector3d(0.0, 0.0, top ? half_length_ : -half_length_);
}

BoundingSphere Capsule::boundingSphere() const {
  return {Eigen::Vector3d::Zero(), half_length_ + radius_};
}

// ---------------------------------------------------------------------------------------------
// Box

namespace {
/// Validates x, then y, then z (constructor arguments have no evaluation order), so the message
/// names the first bad size.
Eigen::Vector3d checkedHalfSizes(const Eigen::Vector3d& sizes) {
  const double x = requirePositive(sizes.x(), "box", "size x");
  const double y = requirePositive(sizes.y(), "box", "size y");
  const double z = requirePositive(sizes.z(), "box", "size z");
  return 0.5 * Eigen::Vector3d(x, y, z);
}
}  // namespace

Box::Box(const Eigen::Vector3d& sizes) : half_sizes_(checkedHalfSizes(sizes)) {}

Eigen::Vector3d Box::coreSupport(const Eigen::Vector3d& direction, SupportHint& /*hint*/) const {
  return Eigen::Vector3d(direction.x() >= 0.0 ? half_sizes_.x() : -half_sizes_.x(),
                         direction.y() >= 0.0 ? half_sizes_.y() : -half_sizes_.y(),
                         direction.z() >= 0.0 ? half_sizes_.z() : -half_sizes_.z());
}

BoundingSphere Box::boundingSphere() const {
  return {Eigen::Vector3d::Zero(), half_sizes_.norm()};
}

// ---------------------------------------------------------------------------------------------
// ConvexPolytope

ConvexPolytope ConvexPolytope::fromPoints(const std::vector<Eigen::Vector3d>& points,
                                          double margin) {
  return ConvexPolytope(computeConvexHull(points), margin);
}

ConvexPolytope::ConvexPolytope(const ConvexHull& hull, double margin) {
  build(hull.vertices, hull.triangles, margin);
}

ConvexPolytope::ConvexPolytope(const std::vector<Eigen::Vector3d>& points,
                               const std::vector<std::array<int, 3>>& triangles, double margin) {
  build(points, triangles, margin);
}

void ConvexPolytope::build(const std::vector<Eigen::Vector3d>& points,
                           const std::vector<std::array<int, 3>>& triangles, double margin) {
  margin_ = requireMargin(margin, "convex polytope");
  if (points.empty()) throw GeometryError("convex polytope: no points");
  for (size_t i = 0; i < points.size(); ++i)
    if (!points[i].allFinite())
      throw GeometryError("convex polytope: point " + std::to_string(i) + " is not finite");
  const int point_count = static_cast<int>(points.size());
  for (size_t t = 0; t < triangles.size(); ++t)
    for (int index : triangles[t])
      if (index < 0 || index >= point_count)
        throw GeometryError("convex polytope: triangle " + std::to_string(t) + " uses point " +
                            std::to_string(index) + ", expected an index in [0, " +
                            std::to_string(point_count) + ")");

  // Keep the points the triangles use (a qhull file lists interior points too), in their order.
  std::vector<int> new_index(points.size(), triangles.empty() ? 0 : -1);
  if (triangles.empty()) {
    vertices_ = points;
    for (int i = 0; i < point_count; ++i)
      new_index[i] = i;
  } else {
    for (const auto& triangle : triangles)
      for (int index : triangle)
        new_index[index] = 0;
    for (int i = 0; i < point_count; ++i)
      if (new_index[i] == 0) {
        new_index[i] = static_cast<int>(vertices_.size());
        vertices_.push_back(points[i]);
      }
  }
  const int vertex_count = static_cast<int>(vertices_.size());

  // Edge graph as sorted, duplicate-free neighbour lists in CSR form.
  std::vector<std::vector<int>> adjacency(vertex_count);
  for (const auto& triangle : triangles)
    for (int e = 0; e < 3; ++e) {
      const int u = new_index[triangle[e]];
      const int v = new_index[triangle[(e + 1) % 3]];
      if (u == v) continue;
      adjacency[u].push_back(v);
      adjacency[v].push_back(u);
    }
  neighbour_offsets_.assign(1, 0);
  for (auto& list : adjacency) {
    std::sort(list.begin(), list.end());
    list.erase(std::unique(list.begin(), list.end()), list.end());
    neighbours_.insert(neighbours_.end(), list.begin(), list.end());
    neighbour_offsets_.push_back(static_cast<int>(neighbours_.size()));
  }

  // Bounding sphere: centred on the box of the vertices (cheap, within √3 of optimal).
  Eigen::Vector3d lower = vertices_.front(), upper = vertices_.front();
  for (const auto& p : vertices_) {
    lower = lower.cwiseMin(p);
    upper = upper.cwiseMax(p);
  }
  bounding_sphere_.center = 0.5 * (lower + upper);
  double radius = 0.0;
  for (const auto& p : vertices_)
    radius = std::max(radius, (p - bounding_sphere_.center).norm());
  bounding_sphere_.radius = radius + margin_;
}

int ConvexPolytope::scanSupport(const Eigen::Vector3d& direction) const {
  int best = 0;
  double best_value = vertices_[0].dot(direction);
  const int count = static_cast<int>(vertices_.size());
  for (int i = 1; i < count; ++i) {
    const double value = vertices_[i].dot(direction);
    if (value > best_value) {
      best_value = value;
      best = i;
    }
  }
  return best;
}

Eigen::Vector3d ConvexPolytope::coreSupport(const Eigen::Vector3d& direction,
                                            SupportHint& hint) const {
  const int count = static_cast<int>(vertices_.size());
  if (count < kScanBelowVertexCount || neighbours_.empty() || hint.feature < 0 ||
      hint.feature >= count) {
    hint.feature = scanSupport(direction);
    return vertices_[hint.feature];
  }
  // Steepest ascent over the edge graph. Strict improvement only, so plateaus (coplanar
  // vertices) end the climb instead of cycling; every vertex of a plateau is a maximum.
  int current = hint.feature;
  double current_value = vertices_[current].dot(direction);
  for (int step = 0; step < kMaxClimbSteps; ++step) {
    int best = current;
    double best_value = current_value;
    const int* first = neighbours(current);
    const int* last = first + neighbourCount(current);
    for (const int* it = first; it != last; ++it) {
      const double value = vertices_[*it].dot(direction);
      if (value > best_value) {
        best_value = value;
        best = *it;
      }
    }
    if (best == current) {
      hint.feature = current;
      return vertices_[current];
    }
    current = best;
    current_value = best_value;
  }
  // A climb this long means the hint was far off (or the graph is not that of a convex
  // polytope): a scan is both cheaper from here and always right.
  hint.feature = scanSupport(direction);
  return vertices_[hint.feature];
}

}  // namespace clearance::geometry
