#pragma once
// Shared helpers of the distance tests: poses, random shapes, surface distance functions.

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <fstream>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "clearance/geometry/convex_hull.hpp"
#include "clearance/geometry/distance.hpp"
#include "clearance/geometry/shapes.hpp"

namespace clearance::geometry::test {

inline Eigen::Isometry3d makePose(
    const Eigen::Vector3d& translation,
    const Eigen::Quaterniond& rotation = Eigen::Quaterniond::Identity()) {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear() = rotation.normalized().toRotationMatrix();
  pose.translation() = translation;
  return pose;
}

inline Eigen::Quaterniond randomRotation(std::mt19937_64& rng) {
  std::normal_distribution<double> normal(0.0, 1.0);
  Eigen::Quaterniond q(normal(rng), normal(rng), normal(rng), normal(rng));
  return q.normalized();
}

inline Eigen::Isometry3d randomPose(std::mt19937_64& rng, double translation_range) {
  std::uniform_real_distribution<double> uniform(-translation_range, translation_range);
  return makePose(Eigen::Vector3d(uniform(rng), uniform(rng), uniform(rng)), randomRotation(rng));
}

/// Points on an ellipsoid with semi-axes `axes` (so every point is a hull vertex: strictly convex).
inline std::vector<Eigen::Vector3d> ellipsoidPoints(std::mt19937_64& rng, int count,
                                                    const Eigen::Vector3d& axes) {
  std::normal_distribution<double> normal(0.0, 1.0);
  std::vector<Eigen::Vector3d> points;
  for (int i = 0; i < count; ++i) {
    Eigen::Vector3d p(normal(rng), normal(rng), normal(rng));
    points.push_back(axes.cwiseProduct(p.normalized()));
  }
  return points;
}

/// Signed distance of a point (shape frame) to the surface of each shape type.
inline double surfaceDistance(const Sphere& s, const Eigen::Vector3d& p) {
  return p.norm() - s.radius();
}
inline double surfaceDistance(const Capsule& c, const Eigen::Vector3d& p) {
  const double half = 0.5 * c.length();
  const Eigen::Vector3d axis_point(0.0, 0.0, std::clamp(p.z(), -half, half));
  return (p - axis_point).norm() - c.radius();
}
inline double surfaceDistance(const Box& b, const Eigen::Vector3d& p) {
  const Eigen::Vector3d q = p.cwiseAbs() - 0.5 * b.sizes();
  const double outside = q.cwiseMax(0.0).norm();
  const double inside = std::min(q.maxCoeff(), 0.0);
  return outside + inside;
}

/// The facet planes (unit outward normal n, offset d: n·x <= d inside) of a hull.
struct Plane {
  Eigen::Vector3d normal;
  double offset;
};
inline std::vector<Plane> hullPlanes(const ConvexHull& hull) {
  std::vector<Plane> planes;
  for (const auto& t : hull.triangles) {
    const Eigen::Vector3d& a = hull.vertices[t[0]];
    const Eigen::Vector3d n = (hull.vertices[t[1]] - a).cross(hull.vertices[t[2]] - a).normalized();
    planes.push_back({n, n.dot(a)});
  }
  return planes;
}
/// max over planes of n·p - d: 0 on the surface, < 0 inside (a lower bound of the outside
/// distance).
inline double planeDistance(const std::vector<Plane>& planes, const Eigen::Vector3d& p) {
  double worst = -1e300;
  for (const auto& plane : planes)
    worst = std::max(worst, plane.normal.dot(p) - plane.offset);
  return worst;
}

/// Reads the points and triangles of a qhull "-ch.txt" file (3; n f r; points; f lines "3 i j k").
inline bool readChFile(const std::string& path, std::vector<Eigen::Vector3d>& points,
                       std::vector<std::array<int, 3>>& triangles) {
  std::ifstream in(path);
  int dimension = 0, point_count = 0, facet_count = 0, ridge_count = 0;
  if (!(in >> dimension >> point_count >> facet_count >> ridge_count) || dimension != 3)
    return false;
  points.resize(point_count);
  for (auto& p : points)
    if (!(in >> p.x() >> p.y() >> p.z())) return false;
  triangles.resize(facet_count);
  for (auto& t : triangles) {
    int n = 0;
    if (!(in >> n >> t[0] >> t[1] >> t[2]) || n != 3) return false;
  }
  return true;
}

}  // namespace clearance::geometry::test
