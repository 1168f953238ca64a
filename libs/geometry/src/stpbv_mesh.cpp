// Tessellation of an STP-BV by support points, OBJ output and volume (see stpbv_mesh.hpp).

#include "clearance/geometry/stpbv_mesh.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <optional>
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
constexpr double kPiValue = 3.14159265358979323846;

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

namespace {

/// Gauss-Legendre nodes and weights on [0, 1].
struct Quadrature {
  std::vector<double> x, w;
};
Quadrature gaussLegendre(int n) {
  Quadrature q;
  for (int i = 0; i < n; ++i) {
    // Newton on P_n from the Chebyshev guess.
    double z = std::cos(kPiValue * (i + 0.75) / (n + 0.5)), dp = 0.0;
    for (int it = 0; it < 100; ++it) {
      double p0 = 1.0, p1 = z;
      for (int k = 2; k <= n; ++k) {
        const double p2 = ((2.0 * k - 1.0) * z * p1 - (k - 1.0) * p0) / k;
        p0 = p1;
        p1 = p2;
      }
      dp = n * (z * p1 - p0) / (z * z - 1.0);
      const double step = p1 / dp;
      z -= step;
      if (std::abs(step) < 1e-16) break;
    }
    q.x.push_back(0.5 * (1.0 - z));
    q.w.push_back(1.0 / ((1.0 - z * z) * dp * dp));  // 2/((1−z²)P'²) on [−1, 1], halved
  }
  return q;
}

/// ∫ dΩ and ∫ n dΩ over a region of the unit sphere.
struct Moments {
  double omega = 0.0;
  Eigen::Vector3d n = Eigen::Vector3d::Zero();
};

/// The moments of the fan from the unit direction z to an arc x(t), t ∈ [0, 1] (unit vectors,
/// derivative dx): q(s, t) = (1 − s) z + s x(t) projected to the sphere, dΩ = q·(q_s × q_t)/|q|³.
/// The sign follows the arc's sense; a fan of a region star-shaped about z is one piece of it.
template <class Arc>
Moments fan(const Eigen::Vector3d& z, const Arc& arc, const Quadrature& g) {
  Moments m;
  for (std::size_t i = 0; i < g.x.size(); ++i) {
    Eigen::Vector3d x, dx;
    arc(g.x[i], x, dx);
    const Eigen::Vector3d side = (x - z).cross(dx);
    for (std::size_t j = 0; j < g.x.size(); ++j) {
      const double s = g.x[j];
      const Eigen::Vector3d q = (1.0 - s) * z + s * x;
      const double len = q.norm();
      const double d_omega = g.w[i] * g.w[j] * s * q.dot(side) / (len * len * len);
      m.omega += d_omega;
      m.n += d_omega * q / len;
    }
  }
  return m;
}

void addPiece(Moments& total, const Moments& piece) {
  const double sign = piece.omega < 0.0 ? -1.0 : 1.0;
  total.omega += sign * piece.omega;
  total.n += sign * piece.n;
}

struct VolumeTerms {
  double volume = 0.0, closure = 0.0;  // (1/3) Σ ∫ x·n dA, Σ |D| (4π when the regions tile)
};

std::optional<VolumeTerms> volumeTerms(const StpBvDescription& d, const Quadrature& g) {
  const int ns = static_cast<int>(d.small_spheres.size());
  const int nb = static_cast<int>(d.big_spheres.size());
  if (nb == 0) return std::nullopt;
  const double rho = d.R - d.r;
  std::vector<Moments> vertex(static_cast<std::size_t>(ns));
  std::vector<Eigen::Vector3d> interior(static_cast<std::size_t>(ns), Eigen::Vector3d::Zero());
  VolumeTerms terms;
  double sum = 0.0;
  // Faces: geodesic triangles of the directions from the centre to the vertices.
  for (const StpBvBigSphere& big : d.big_spheres) {
    std::array<Eigen::Vector3d, 3> c;
    for (int k = 0; k < 3; ++k)
      c[static_cast<std::size_t>(k)] =
          (big.vertices[static_cast<std::size_t>(k)] - big.center).normalized();
    const Eigen::Vector3d z = (c[0] + c[1] + c[2]).normalized();
    Moments face;
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector3d& a = c[static_cast<std::size_t>(k)];
      const Eigen::Vector3d& b = c[static_cast<std::size_t>((k + 1) % 3)];
      addPiece(face, fan(
                         z,
                         [&](double t, Eigen::Vector3d& x, Eigen::Vector3d& dx) {
                           const Eigen::Vector3d q = (1.0 - t) * a + t * b;
                           const double len = q.norm();
                           x = q / len;
                           dx = (b - a - x * x.dot(b - a)) / len;
                         },
                         g));
    }
    sum += d.R * d.R * (big.center.dot(face.n) + d.R * face.omega);
    terms.closure += face.omega;
  }
  // Tori: x(θ, ψ) = C(θ) + R n, n = −cos ψ e(θ) + sin ψ a, over the arc of centres between the
  // two faces and ψ ∈ [−ψ0, ψ0] between the two vertices; their end arcs bound the vertices.
  for (const StpBvTorus& torus : d.tori) {
    if (!torus.real) continue;
    const int f1 = torus.planes[0].neighbour - ns, f2 = torus.planes[1].neighbour - ns;
    const int s1 = torus.cones[0].neighbour, s2 = torus.cones[1].neighbour;
    if (f1 < 0 || f1 >= nb || f2 < 0 || f2 >= nb || s1 < 0 || s1 >= ns || s2 < 0 || s2 >= ns)
      return std::nullopt;
    const Eigen::Vector3d& M = torus.center;
    const Eigen::Vector3d axis = torus.axis.normalized();
    const double dist = torus.circle_radius;
    if (!(dist > 0.0)) return std::nullopt;
    const Eigen::Vector3d u = (d.big_spheres[static_cast<std::size_t>(f1)].center - M).normalized();
    const Eigen::Vector3d w = axis.cross(u);
    const Eigen::Vector3d to2 = d.big_spheres[static_cast<std::size_t>(f2)].center - M;
    const double span = std::atan2(to2.dot(w), to2.dot(u));  // θ from 0 to span
    const Eigen::Vector3d& p1 = d.small_spheres[static_cast<std::size_t>(s1)].center;
    const Eigen::Vector3d& p2 = d.small_spheres[static_cast<std::size_t>(s2)].center;
    const double psi0 = std::asin(std::clamp(0.5 * (p1 - p2).norm() / rho, 0.0, 1.0));
    double patch = 0.0, normals = 0.0;
    for (std::size_t i = 0; i < g.x.size(); ++i) {
      const double th = g.x[i] * span;
      const Eigen::Vector3d e = std::cos(th) * u + std::sin(th) * w;
      const Eigen::Vector3d de = -std::sin(th) * u + std::cos(th) * w;
      const Eigen::Vector3d C = M + dist * e;
      for (std::size_t j = 0; j < g.x.size(); ++j) {
        const double psi = (2.0 * g.x[j] - 1.0) * psi0;
        const Eigen::Vector3d n = -std::cos(psi) * e + std::sin(psi) * axis;
        const Eigen::Vector3d x = C + d.R * n;
        const Eigen::Vector3d x_th = dist * de - d.R * std::cos(psi) * de;
        const Eigen::Vector3d x_psi = d.R * (std::sin(psi) * e + std::cos(psi) * axis);
        const double weight = g.w[i] * g.w[j] * std::abs(span) * 2.0 * psi0;
        patch += weight * x.dot(n) * x_th.cross(x_psi).norm();
        normals += weight * std::cos(psi);
      }
    }
    sum += patch;
    terms.closure += normals;
    // The end arcs: directions (p − C(θ))/ρ for θ over the span, one per vertex.
    for (const Eigen::Vector3d* p : {&p1, &p2}) {
      const int id = p == &p1 ? s1 : s2;
      const auto arc = [&](double t, Eigen::Vector3d& x, Eigen::Vector3d& dx) {
        const double th = t * span;
        const Eigen::Vector3d e = std::cos(th) * u + std::sin(th) * w;
        const Eigen::Vector3d de = -std::sin(th) * u + std::cos(th) * w;
        x = (*p - M - dist * e) / rho;
        dx = -dist * span * de / rho;
      };
      Eigen::Vector3d x0, x1, unused;
      arc(0.0, x0, unused);
      arc(1.0, x1, unused);
      interior[static_cast<std::size_t>(id)] += x0 + x1;
    }
  }
  // Vertices: fans from the mean of their corners to the tori's end arcs.
  for (const StpBvTorus& torus : d.tori) {
    if (!torus.real) continue;
    const int f1 = torus.planes[0].neighbour - ns, f2 = torus.planes[1].neighbour - ns;
    const Eigen::Vector3d& M = torus.center;
    const Eigen::Vector3d axis = torus.axis.normalized();
    const double dist = torus.circle_radius;
    const Eigen::Vector3d u = (d.big_spheres[static_cast<std::size_t>(f1)].center - M).normalized();
    const Eigen::Vector3d w = axis.cross(u);
    const Eigen::Vector3d to2 = d.big_spheres[static_cast<std::size_t>(f2)].center - M;
    const double span = std::atan2(to2.dot(w), to2.dot(u));
    for (int end = 0; end < 2; ++end) {
      const int id = torus.cones[static_cast<std::size_t>(end)].neighbour;
      const Eigen::Vector3d& p = d.small_spheres[static_cast<std::size_t>(id)].center;
      const Eigen::Vector3d z = interior[static_cast<std::size_t>(id)].normalized();
      addPiece(vertex[static_cast<std::size_t>(id)],
               fan(
                   z,
                   [&](double t, Eigen::Vector3d& x, Eigen::Vector3d& dx) {
                     const double th = t * span;
                     const Eigen::Vector3d e = std::cos(th) * u + std::sin(th) * w;
                     const Eigen::Vector3d de = -std::sin(th) * u + std::cos(th) * w;
                     x = (p - M - dist * e) / rho;
                     dx = -dist * span * de / rho;
                   },
                   g));
    }
  }
  for (int i = 0; i < ns; ++i) {
    const Moments& m = vertex[static_cast<std::size_t>(i)];
    sum +=
        d.r * d.r * (d.small_spheres[static_cast<std::size_t>(i)].center.dot(m.n) + d.r * m.omega);
    terms.closure += m.omega;
  }
  terms.volume = sum / 3.0;
  return terms;
}

}  // namespace

std::optional<VolumeEstimate> integrateStpBvVolume(const StpBv& stpbv) {
  static const Quadrature coarse = gaussLegendre(8), fine = gaussLegendre(16);
  const auto a = volumeTerms(stpbv.description(), coarse);
  const auto b = volumeTerms(stpbv.description(), fine);
  constexpr double kClosure = 1e-9;  // the regions must tile the sphere of directions
  if (!a || !b || std::abs(b->closure - 4.0 * kPiValue) > kClosure * 4.0 * kPiValue)
    return std::nullopt;
  VolumeEstimate estimate;
  estimate.volume = b->volume;
  estimate.lower_bound = b->volume - std::abs(b->volume - a->volume);
  estimate.error_estimate = std::abs(b->volume - a->volume);
  return estimate;
}

int volumeSubdivisions(const StpBv& stpbv, std::size_t point_budget, int max_level) {
  const StpBvDescription& d = stpbv.description();
  std::size_t tori = 0;
  for (const auto& torus : d.tori)
    tori += torus.real ? 1 : 0;
  const auto points = [&](int s) {
    const std::size_t n = std::size_t{1} << s;
    return 10 * (std::size_t{1} << (2 * s)) + 2 + d.big_spheres.size() * (n + 1) * (n + 2) / 2 +
           tori * (n + 1) * (n + 1);
  };
  int level = 0;
  while (level < max_level && points(level + 2) <= point_budget)
    ++level;
  return level;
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
