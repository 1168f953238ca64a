#pragma once
// Helpers shared by the STP-BV tests: direction sets and support functions of point sets.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

namespace clearance::testing {

/// A file's bytes.
inline std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream buffer;
  buffer << in.rdbuf();
  return buffer.str();
}

/// `count` unit directions on a Fibonacci spiral (near uniform, deterministic).
inline std::vector<Eigen::Vector3d> fibonacciDirections(int count) {
  std::vector<Eigen::Vector3d> out;
  out.reserve(static_cast<std::size_t>(count));
  const double golden = M_PI * (3.0 - std::sqrt(5.0));
  for (int i = 0; i < count; ++i) {
    const double z = 1.0 - (2.0 * i + 1.0) / count;
    const double radius = std::sqrt(std::max(0.0, 1.0 - z * z));
    const double phi = golden * i;
    out.emplace_back(radius * std::cos(phi), radius * std::sin(phi), z);
  }
  return out;
}

/// Support value h(v) = max_p p·v of a point set (its convex hull's support).
inline double pointSupport(const std::vector<Eigen::Vector3d>& points, const Eigen::Vector3d& v) {
  double best = -1e300;
  for (const auto& p : points)
    best = std::max(best, p.dot(v));
  return best;
}

}  // namespace clearance::testing
