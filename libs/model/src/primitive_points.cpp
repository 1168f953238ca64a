#include "clearance/model/primitive_points.hpp"

#include <Eigen/Geometry>
#include <array>
#include <cmath>
#include <map>

#include "clearance/model/error.hpp"

namespace clearance::model {
namespace {

void requirePositive(double value, const char* field, const std::string& where) {
  if (!(value > 0.0) || !std::isfinite(value))
    throw ModelError(where + ": " + field + " is " + std::to_string(value) +
                     "; expected a positive size (m)");
}

}  // namespace

std::vector<Eigen::Vector3d> boxPoints(const Eigen::Vector3d& size, const std::string& where) {
  requirePositive(size.x(), "box size x", where);
  requirePositive(size.y(), "box size y", where);
  requirePositive(size.z(), "box size z", where);
  std::vector<Eigen::Vector3d> out;
  const Eigen::Vector3d h = 0.5 * size;
  for (int i = 0; i < 8; ++i)
    out.emplace_back((i & 1 ? 1 : -1) * h.x(), (i & 2 ? 1 : -1) * h.y(), (i & 4 ? 1 : -1) * h.z());
  return out;
}

std::vector<Eigen::Vector3d> cylinderPoints(double radius, double length, int segments,
                                            const std::string& where) {
  requirePositive(radius, "cylinder radius", where);
  requirePositive(length, "cylinder length", where);
  if (segments < 3) throw ModelError(where + ": cylinder segments must be >= 3");
  // A regular n-gon with apothem `radius` circumscribes the circle.
  const double circumradius = radius / std::cos(M_PI / segments);
  std::vector<Eigen::Vector3d> out;
  for (int k = 0; k < segments; ++k) {
    const double a = 2.0 * M_PI * k / segments;
    for (double z : {-0.5 * length, 0.5 * length})
      out.emplace_back(circumradius * std::cos(a), circumradius * std::sin(a), z);
  }
  return out;
}

std::vector<Eigen::Vector3d> spherePoints(double radius, int subdivisions,
                                          const std::string& where) {
  requirePositive(radius, "sphere radius", where);
  if (subdivisions < 0 || subdivisions > 4)
    throw ModelError(where + ": sphere subdivisions must be in [0, 4]");
  const double t = (1.0 + std::sqrt(5.0)) / 2.0;
  std::vector<Eigen::Vector3d> v = {{-1, t, 0}, {1, t, 0}, {-1, -t, 0}, {1, -t, 0},
                                    {0, -1, t}, {0, 1, t}, {0, -1, -t}, {0, 1, -t},
                                    {t, 0, -1}, {t, 0, 1}, {-t, 0, -1}, {-t, 0, 1}};
  for (auto& p : v)
    p.normalize();
  std::vector<std::array<int, 3>> faces = {
      {0, 11, 5},  {0, 5, 1},  {0, 1, 7},  {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4},
      {11, 10, 2}, {10, 7, 6}, {7, 1, 8},  {3, 9, 4},  {3, 4, 2},   {3, 2, 6}, {3, 6, 8},
      {3, 8, 9},   {4, 9, 5},  {2, 4, 11}, {6, 2, 10}, {8, 6, 7},   {9, 8, 1}};
  for (int s = 0; s < subdivisions; ++s) {
    std::map<std::pair<int, int>, int> midpoint;
    auto mid = [&](int a, int b) {
      const auto key = std::minmax(a, b);
      auto it = midpoint.find(key);
      if (it != midpoint.end()) return it->second;
      v.push_back((v[a] + v[b]).normalized());
      midpoint[key] = static_cast<int>(v.size()) - 1;
      return static_cast<int>(v.size()) - 1;
    };
    std::vector<std::array<int, 3>> next;
    for (const auto& f : faces) {
      const int ab = mid(f[0], f[1]), bc = mid(f[1], f[2]), ca = mid(f[2], f[0]);
      next.push_back({f[0], ab, ca});
      next.push_back({f[1], bc, ab});
      next.push_back({f[2], ca, bc});
      next.push_back({ab, bc, ca});
    }
    faces.swap(next);
  }
  // Scale so that the closest face plane is at `radius`: the polytope then contains the sphere.
  double min_face_distance = 1.0;
  for (const auto& f : faces) {
    const Eigen::Vector3d n = (v[f[1]] - v[f[0]]).cross(v[f[2]] - v[f[0]]).normalized();
    min_face_distance = std::min(min_face_distance, std::abs(n.dot(v[f[0]])));
  }
  for (auto& p : v)
    p *= radius / min_face_distance;
  return v;
}

}  // namespace clearance::model
