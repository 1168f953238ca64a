// Tessellation of an STP-BV by support points, OBJ output and volume (see stpbv_mesh.hpp).

#include "clearance/geometry/stpbv_mesh.hpp"

#include <Eigen/Geometry>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <utility>

#include "clearance/geometry/convex_hull.hpp"
#include "clearance/geometry/error.hpp"

namespace clearance::geometry {
namespace {

/// Largest accepted subdivision level: 10·4^8 + 2 = 655362 directions is already far beyond what
/// a look at the mesh or a 1e-6 volume needs.
constexpr int kMaxSubdivisions = 8;

/// Unit vertices of an icosahedron subdivided `levels` times (each triangle into four, midpoints
/// pushed to the sphere).
std::vector<Eigen::Vector3d> icosphereDirections(int levels) {
  const double t = (1.0 + std::sqrt(5.0)) / 2.0;
  std::vector<Eigen::Vector3d> v{{-1, t, 0}, {1, t, 0}, {-1, -t, 0}, {1, -t, 0},
                                 {0, -1, t}, {0, 1, t}, {0, -1, -t}, {0, 1, -t},
                                 {t, 0, -1}, {t, 0, 1}, {-t, 0, -1}, {-t, 0, 1}};
  for (auto& x : v)
    x.normalize();
  std::vector<std::array<int, 3>> faces{
      {0, 11, 5},  {0, 5, 1},  {0, 1, 7},  {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4},
      {11, 10, 2}, {10, 7, 6}, {7, 1, 8},  {3, 9, 4},  {3, 4, 2},   {3, 2, 6}, {3, 6, 8},
      {3, 8, 9},   {4, 9, 5},  {2, 4, 11}, {6, 2, 10}, {8, 6, 7},   {9, 8, 1}};
  for (int level = 0; level < levels; ++level) {
    std::map<std::pair<int, int>, int> midpoint;
    auto middle = [&](int a, int b) {
      const std::pair<int, int> key{std::min(a, b), std::max(a, b)};
      auto it = midpoint.find(key);
      if (it != midpoint.end()) return it->second;
      v.push_back((v[static_cast<std::size_t>(a)] + v[static_cast<std::size_t>(b)]).normalized());
      const int index = static_cast<int>(v.size()) - 1;
      midpoint[key] = index;
      return index;
    };
    std::vector<std::array<int, 3>> finer;
    for (const auto& f : faces) {
      const int ab = middle(f[0], f[1]);
      const int bc = middle(f[1], f[2]);
      const int ca = middle(f[2], f[0]);
      finer.push_back({f[0], ab, ca});
      finer.push_back({f[1], bc, ab});
      finer.push_back({f[2], ca, bc});
      finer.push_back({ab, bc, ca});
    }
    faces = std::move(finer);
  }
  return v;
}

}  // namespace

TriangleMesh tessellateStpBv(const StpBv& stpbv, int subdivisions) {
  if (subdivisions < 0 || subdivisions > kMaxSubdivisions)
    throw GeometryError("tessellateStpBv: subdivisions must be in [0, " +
                        std::to_string(kMaxSubdivisions) + "], got " +
                        std::to_string(subdivisions));
  const StpBvDescription& d = stpbv.description();
  const int small_count = static_cast<int>(d.small_spheres.size());
  const int big_count = static_cast<int>(d.big_spheres.size());
  std::vector<Eigen::Vector3d> directions = icosphereDirections(subdivisions);
  const int n = 1 << subdivisions;  // grid intervals per side of a face or torus
  // Faces: barycentric grid of the directions toward the triangle's corners (inside its region).
  for (const auto& big : d.big_spheres) {
    std::array<Eigen::Vector3d, 3> corner;
    for (int k = 0; k < 3; ++k)
      corner[static_cast<std::size_t>(k)] =
          (big.vertices[static_cast<std::size_t>(k)] - big.center).normalized();
    for (int i = 0; i <= n; ++i)
      for (int j = 0; i + j <= n; ++j)
        directions.push_back(
            ((n - i - j) * corner[0] + i * corner[1] + j * corner[2]).normalized());
  }
  // Tori: bilinear grid between the directions at both ends toward both faces.
  for (const auto& torus : d.tori) {
    if (!torus.real) continue;
    const int face1 = torus.planes[0].neighbour - small_count;
    const int face2 = torus.planes[1].neighbour - small_count;
    if (face1 < 0 || face1 >= big_count || face2 < 0 || face2 >= big_count) continue;
    const Eigen::Vector3d& c1 = d.big_spheres[static_cast<std::size_t>(face1)].center;
    const Eigen::Vector3d& c2 = d.big_spheres[static_cast<std::size_t>(face2)].center;
    const int s1 = torus.cones[0].neighbour;
    const int s2 = torus.cones[1].neighbour;
    if (s1 < 0 || s1 >= small_count || s2 < 0 || s2 >= small_count) continue;
    const Eigen::Vector3d& p1 = d.small_spheres[static_cast<std::size_t>(s1)].center;
    const Eigen::Vector3d& p2 = d.small_spheres[static_cast<std::size_t>(s2)].center;
    const Eigen::Vector3d d11 = (p1 - c1).normalized();
    const Eigen::Vector3d d21 = (p2 - c1).normalized();
    const Eigen::Vector3d d12 = (p1 - c2).normalized();
    const Eigen::Vector3d d22 = (p2 - c2).normalized();
    for (int i = 0; i <= n; ++i)
      for (int j = 0; j <= n; ++j) {
        const double a = double(i) / n;
        const double b = double(j) / n;
        directions.push_back(
            ((1 - a) * ((1 - b) * d11 + b * d21) + a * ((1 - b) * d12 + b * d22)).normalized());
      }
  }
  std::vector<Eigen::Vector3d> points;
  points.reserve(directions.size());
  SupportHint hint;
  for (const auto& v : directions)
    points.push_back(stpbv.support(v, hint));
  const ConvexHull hull = computeConvexHull(points);
  return TriangleMesh{hull.vertices, hull.triangles};
}

void writeObj(const TriangleMesh& mesh, const std::string& path) {
  std::ofstream out(path, std::ios::trunc);
  if (!out) throw GeometryError(path + ": cannot open the file for writing");
  out << "# STP-BV surface, " << mesh.vertices.size() << " vertices, " << mesh.triangles.size()
      << " triangles (m)\n";
  char line[128];
  for (const auto& v : mesh.vertices) {
    std::snprintf(line, sizeof line, "v %.9g %.9g %.9g\n", v.x(), v.y(), v.z());
    out << line;
  }
  for (const auto& t : mesh.triangles)
    out << "f " << t[0] + 1 << ' ' << t[1] + 1 << ' ' << t[2] + 1 << "\n";
  out.close();
  if (!out) throw GeometryError(path + ": writing failed");
}

VolumeEstimate estimateStpBvVolume(const StpBv& stpbv, int subdivisions) {
  auto volume_of = [](const TriangleMesh& mesh) {
    double six_volume = 0.0;
    for (const auto& t : mesh.triangles)
      six_volume += mesh.vertices[static_cast<std::size_t>(t[0])].dot(
          mesh.vertices[static_cast<std::size_t>(t[1])].cross(
              mesh.vertices[static_cast<std::size_t>(t[2])]));
    return six_volume / 6.0;
  };
  const double coarse = volume_of(tessellateStpBv(stpbv, subdivisions));
  const double fine = volume_of(tessellateStpBv(stpbv, subdivisions + 1));
  VolumeEstimate estimate;
  estimate.lower_bound = fine;
  estimate.volume = fine + (fine - coarse) / 3.0;
  estimate.error_estimate = std::abs(fine - coarse) / 3.0;
  return estimate;
}

double stpbvVolume(const StpBv& stpbv, int subdivisions) {
  return estimateStpBvVolume(stpbv, subdivisions).volume;
}

}  // namespace clearance::geometry
