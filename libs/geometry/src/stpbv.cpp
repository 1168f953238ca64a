// STP-BV runtime: patches in flat arrays and the support walk with temporal coherence
// (METHOD.md §1, "support point in direction v").

#include "clearance/geometry/stpbv.hpp"

#include <Eigen/Geometry>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <random>
#include <string>

#include "clearance/geometry/error.hpp"

namespace clearance::geometry {
namespace {

// ---------------------------------------------------------------------------------------------
// Smallest enclosing sphere (Welzl's algorithm in its iterative, move-to-front-free form: a ball
// is rebuilt with the offending point on its boundary; expected linear time after a shuffle).

/// A point counts as inside a candidate ball when its squared distance exceeds the squared radius
/// by at most this fraction (absorbs the rounding of the circumcentre formulas).
constexpr double kEnclosingRelativeSlack = 1e-12;

struct Ball {
  Eigen::Vector3d center = Eigen::Vector3d::Zero();
  double radius2 = 0.0;
};

bool inside(const Ball& ball, const Eigen::Vector3d& p, double scale2) {
  return (p - ball.center).squaredNorm() <=
         ball.radius2 + kEnclosingRelativeSlack * std::max(ball.radius2, scale2);
}

Ball ballOf2(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return {(a + b) / 2.0, (a - b).squaredNorm() / 4.0};
}

/// Ball with a, b, c on its boundary, centred in their plane (circumcircle); for (nearly)
/// collinear points, the ball of the farthest pair.
Ball ballOf3(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
  const Eigen::Vector3d ab = b - a;
  const Eigen::Vector3d ac = c - a;
  const Eigen::Vector3d n = ab.cross(ac);
  const double n2 = n.squaredNorm();
  if (n2 <= 1e-24 * ab.squaredNorm() * ac.squaredNorm()) {
    Ball best = ballOf2(a, b);
    for (const Ball& candidate : {ballOf2(a, c), ballOf2(b, c)})
      if (candidate.radius2 > best.radius2) best = candidate;
    return best;
  }
  const Eigen::Vector3d offset =
      (ac.squaredNorm() * n.cross(ab) + ab.squaredNorm() * ac.cross(n)) / (2.0 * n2);
  return {a + offset, offset.squaredNorm()};
}

/// Ball with a, b, c, d on its boundary (circumsphere); for (nearly) coplanar points, the smallest
/// of the 3-point balls that contains all four.
Ball ballOf4(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c,
             const Eigen::Vector3d& d, double scale2) {
  Eigen::Matrix3d m;
  m.row(0) = (b - a).transpose();
  m.row(1) = (c - a).transpose();
  m.row(2) = (d - a).transpose();
  const Eigen::Vector3d rhs(m.row(0).squaredNorm() / 2.0, m.row(1).squaredNorm() / 2.0,
                            m.row(2).squaredNorm() / 2.0);
  const double det = m.determinant();
  const double scale = m.row(0).norm() * m.row(1).norm() * m.row(2).norm();
  if (std::abs(det) > 1e-12 * scale) {
    const Eigen::Vector3d offset = m.partialPivLu().solve(rhs);
    return {a + offset, offset.squaredNorm()};
  }
  Ball best;
  best.radius2 = std::numeric_limits<double>::infinity();
  const std::array<std::array<const Eigen::Vector3d*, 4>, 4> triples{
      {{&a, &b, &c, &d}, {&a, &b, &d, &c}, {&a, &c, &d, &b}, {&b, &c, &d, &a}}};
  for (const auto& t : triples) {
    const Ball candidate = ballOf3(*t[0], *t[1], *t[2]);
    if (inside(candidate, *t[3], scale2) && candidate.radius2 < best.radius2) best = candidate;
  }
  return best;
}

/// Runtime ids are file ids with the big-sphere triangles replaced by their merged patches and the
/// real tori shifted accordingly.
struct IdMap {
  int small_count = 0;
  int big_count = 0;
  std::vector<int> big_to_merged;
  int merged_count = 0;
  int real_torus_count = 0;

  int total() const { return small_count + big_count + real_torus_count; }
  int toRuntime(int file_id) const {
    if (file_id < small_count) return file_id;
    if (file_id < small_count + big_count)
      return small_count + big_to_merged[static_cast<std::size_t>(file_id - small_count)];
    return small_count + merged_count + (file_id - small_count - big_count);
  }
};

/// Linked big-sphere triangles are one face when their centres agree to this fraction of R (the
/// builder writes a merged face's triangles with the very same centre).
constexpr double kMergeCenterTolerance = 1e-12;

int findRoot(std::vector<int>& parent, int i) {
  while (parent[static_cast<std::size_t>(i)] != i) {
    parent[static_cast<std::size_t>(i)] =
        parent[static_cast<std::size_t>(parent[static_cast<std::size_t>(i)])];
    i = parent[static_cast<std::size_t>(i)];
  }
  return i;
}

/// v / |v|; `what` and `index` name it when it is not a direction (the message is built only
/// then: the constructor normalises every limit of bodies with 10^5 of them).
Eigen::Vector3d unit(const Eigen::Vector3d& v, const char* what, std::size_t index) {
  const double n = v.norm();
  if (!(n > 0.0) || !std::isfinite(n))
    throw GeometryError("StpBv: " + std::string(what) + " " + std::to_string(index) +
                        " is not a direction");
  return v / n;
}

}  // namespace

BoundingSphere smallestEnclosingSphere(const std::vector<Eigen::Vector3d>& points) {
  if (points.empty()) throw GeometryError("smallestEnclosingSphere: no points");
  std::vector<Eigen::Vector3d> p = points;
  std::mt19937 shuffle_engine(12345u);  // fixed seed: the result is deterministic
  std::shuffle(p.begin(), p.end(), shuffle_engine);
  double scale2 = 0.0;
  for (const auto& q : p)
    scale2 = std::max(scale2, (q - p.front()).squaredNorm());
  scale2 = std::max(scale2, 1e-300);
  Ball ball{p.front(), 0.0};
  for (std::size_t i = 1; i < p.size(); ++i) {
    if (inside(ball, p[i], scale2)) continue;
    ball = Ball{p[i], 0.0};
    for (std::size_t j = 0; j < i; ++j) {
      if (inside(ball, p[j], scale2)) continue;
      ball = ballOf2(p[i], p[j]);
      for (std::size_t k = 0; k < j; ++k) {
        if (inside(ball, p[k], scale2)) continue;
        ball = ballOf3(p[i], p[j], p[k]);
        for (std::size_t l = 0; l < k; ++l) {
          if (inside(ball, p[l], scale2)) continue;
          ball = ballOf4(p[i], p[j], p[k], p[l], scale2);
        }
      }
    }
  }
  // Guard against rounding: the radius covers every point exactly.
  double radius2 = ball.radius2;
  for (const auto& q : p)
    radius2 = std::max(radius2, (q - ball.center).squaredNorm());
  return BoundingSphere{ball.center, std::sqrt(radius2)};
}

StpBv::StpBv(StpBvDescription description) : description_(std::move(description)) {
  const StpBvDescription& d = description_;
  if (!(d.r > 0.0) || !std::isfinite(d.r) || !(d.R > d.r) || !std::isfinite(d.R))
    throw GeometryError("StpBv: radii must satisfy 0 < r < R, got r = " + std::to_string(d.r) +
                        ", R = " + std::to_string(d.R));
  if (d.small_spheres.empty()) throw GeometryError("StpBv: no small sphere");
  IdMap ids;
  ids.small_count = static_cast<int>(d.small_spheres.size());
  ids.big_count = static_cast<int>(d.big_spheres.size());
  for (const auto& t : d.tori)
    ids.real_torus_count += t.real ? 1 : 0;
  const int total = ids.total();
  auto check_id = [&](int id, const char* where, std::size_t index) {
    if (id < 0 || id >= total)
      throw GeometryError("StpBv: " + std::string(where) + " " + std::to_string(index) +
                          " names patch " + std::to_string(id) + ", expected an id in [0, " +
                          std::to_string(total) + ")");
  };
  const double rho = d.R - d.r;  // core (ball hull) radius

  // Merge big-sphere triangles linked through a plane limit and sharing their centre (one face
  // written as triangles). Linked triangles with distinct centres (files from generators that
  // link nearly co-spherical faces) stay separate patches, so that the support stays exact.
  std::vector<int> parent(static_cast<std::size_t>(ids.big_count));
  std::iota(parent.begin(), parent.end(), 0);
  for (int b = 0; b < ids.big_count; ++b) {
    const auto& big = d.big_spheres[static_cast<std::size_t>(b)];
    if (!(big.radius > d.r))
      throw GeometryError("StpBv: big sphere " + std::to_string(b) + " has radius <= r");
    for (const auto& plane : big.planes) {
      check_id(plane.neighbour, "big sphere", static_cast<std::size_t>(b));
      const int other = plane.neighbour - ids.small_count;
      if (other >= 0 && other < ids.big_count &&
          (d.big_spheres[static_cast<std::size_t>(other)].center - big.center).norm() <=
              kMergeCenterTolerance * d.R)
        parent[static_cast<std::size_t>(findRoot(parent, b))] = findRoot(parent, other);
    }
  }
  ids.big_to_merged.assign(static_cast<std::size_t>(ids.big_count), -1);
  std::vector<int> merged_first_triangle;
  for (int b = 0; b < ids.big_count; ++b) {
    const int root = findRoot(parent, b);
    if (ids.big_to_merged[static_cast<std::size_t>(root)] < 0) {
      ids.big_to_merged[static_cast<std::size_t>(root)] = ids.merged_count++;
      merged_first_triangle.push_back(b);
    }
    ids.big_to_merged[static_cast<std::size_t>(b)] =
        ids.big_to_merged[static_cast<std::size_t>(root)];
  }
  merged_big_sphere_count_ = ids.merged_count;
  real_torus_count_ = ids.real_torus_count;

  patches_.reserve(
      static_cast<std::size_t>(ids.small_count + ids.merged_count + ids.real_torus_count));
  // Small spheres: inside every cone.
  for (int s = 0; s < ids.small_count; ++s) {
    const auto& small = d.small_spheres[static_cast<std::size_t>(s)];
    if (!small.center.allFinite())
      throw GeometryError("StpBv: small sphere " + std::to_string(s) + " has a non-finite centre");
    Patch patch{small.center,
                Eigen::Vector3d::Zero(),
                0.0,
                0.0,
                static_cast<std::int32_t>(limits_.size()),
                static_cast<std::int32_t>(small.cones.size()),
                Kind::kSmallSphere};
    for (const auto& cone : small.cones) {
      check_id(cone.neighbour, "small sphere", static_cast<std::size_t>(s));
      limits_.push_back(
          {unit(cone.axis, "a cone axis of small sphere", static_cast<std::size_t>(s)),
           cone.cos_angle, ids.toRuntime(cone.neighbour)});
    }
    patches_.push_back(patch);
  }
  // Merged big spheres: the positive side of every plane that leads out of the merged face.
  // The triangles of each merged face, in file order (one pass: a scan per face was quadratic,
  // 10^8 steps for a 5000-vertex body).
  std::vector<int> face_start(static_cast<std::size_t>(ids.merged_count) + 1, 0);
  for (int b = 0; b < ids.big_count; ++b)
    ++face_start[static_cast<std::size_t>(ids.big_to_merged[static_cast<std::size_t>(b)]) + 1];
  for (std::size_t m = 0; m < static_cast<std::size_t>(ids.merged_count); ++m)
    face_start[m + 1] += face_start[m];
  std::vector<int> face_triangles(static_cast<std::size_t>(ids.big_count));
  {
    std::vector<int> fill(face_start.begin(), face_start.end() - 1);
    for (int b = 0; b < ids.big_count; ++b)
      face_triangles[static_cast<std::size_t>(
          fill[static_cast<std::size_t>(ids.big_to_merged[static_cast<std::size_t>(b)])]++)] = b;
  }
  for (int m = 0; m < ids.merged_count; ++m) {
    const auto& first =
        d.big_spheres[static_cast<std::size_t>(merged_first_triangle[static_cast<std::size_t>(m)])];
    Patch patch{first.center,
                Eigen::Vector3d::Zero(),
                first.radius - d.r,
                0.0,
                static_cast<std::int32_t>(limits_.size()),
                0,
                Kind::kBigSphere};
    for (int k = face_start[static_cast<std::size_t>(m)];
         k < face_start[static_cast<std::size_t>(m) + 1]; ++k) {
      const auto b = static_cast<std::size_t>(face_triangles[static_cast<std::size_t>(k)]);
      for (const auto& plane : d.big_spheres[b].planes) {
        const int next = ids.toRuntime(plane.neighbour);
        if (next == ids.small_count + m) continue;  // internal diagonal of the merged face
        limits_.push_back({unit(plane.normal, "a plane normal of big sphere", b), 0.0, next});
        ++patch.limit_count;
      }
    }
    patches_.push_back(patch);
  }
  // Real tori: outside both cones and on the negative side of both planes, i.e. the flipped
  // limits -axis·v >= -cos and -normal·v >= 0.
  for (std::size_t t = 0; t < d.tori.size(); ++t) {
    const auto& torus = d.tori[t];
    for (const auto& cone : torus.cones)
      check_id(cone.neighbour, "torus", t);
    for (const auto& plane : torus.planes)
      check_id(plane.neighbour, "torus", t);
    if (!torus.real) continue;
    if (!(torus.sphere_radius > d.r) || !(torus.circle_radius >= 0.0))
      throw GeometryError("StpBv: torus " + std::to_string(t) + " has invalid radii");
    Patch patch{
        torus.center,        unit(torus.axis, "the axis of torus", t),  torus.sphere_radius - d.r,
        torus.circle_radius, static_cast<std::int32_t>(limits_.size()), 4,
        Kind::kTorus};
    for (const auto& cone : torus.cones)
      limits_.push_back({-unit(cone.axis, "a cone axis of torus", t), -cone.cos_angle,
                         ids.toRuntime(cone.neighbour)});
    for (const auto& plane : torus.planes)
      limits_.push_back(
          {-unit(plane.normal, "a plane normal of torus", t), 0.0, ids.toRuntime(plane.neighbour)});
    patches_.push_back(patch);
  }

  for (Limit& limit : limits_) {
    const Patch& next = patches_[static_cast<std::size_t>(limit.next)];
    limit.next_first = next.first_limit;
    limit.next_count = next.limit_count;
  }

  // Bounding sphere: a ball of radius <= rho containing the vertices contains their ball hull
  // (such a ball is an intersection of rho-balls), so the smallest enclosing sphere of the
  // vertices, grown by r, bounds the STP-BV. Otherwise (not a valid ball hull) fall back to a
  // bound from every patch's extent.
  const std::vector<Eigen::Vector3d> centres = vertices();
  BoundingSphere sphere = smallestEnclosingSphere(centres);
  if (sphere.radius > rho) {
    double radius = 0.0;
    for (const auto& patch : patches_)
      radius = std::max(
          radius, (patch.center - sphere.center).norm() + patch.circle_radius + patch.core_radius);
    sphere.radius = radius;
  }
  sphere.radius += d.r;
  bounding_sphere_ = sphere;
  buildStartGrid();
}

int StpBv::gridCell(const Eigen::Vector3d& v) const {
  // Cube map: the face of the largest |coordinate| (and its sign), then the other two coordinates
  // over it, each in [-1, 1], cut into grid_ intervals.
  const Eigen::Vector3d a = v.cwiseAbs();
  int axis = 0;
  if (a.y() > a[axis]) axis = 1;
  if (a.z() > a[axis]) axis = 2;
  const double major = a[axis];
  if (!(major > 0.0)) return 0;
  const int face = 2 * axis + (v[axis] < 0.0 ? 1 : 0);
  const double s = v[(axis + 1) % 3] / major, t = v[(axis + 2) % 3] / major;
  const int i = std::clamp(static_cast<int>((s + 1.0) * 0.5 * grid_), 0, grid_ - 1);
  const int j = std::clamp(static_cast<int>((t + 1.0) * 0.5 * grid_), 0, grid_ - 1);
  return (face * grid_ + i) * grid_ + j;
}

void StpBv::buildStartGrid() {
  // About one cell per patch (at least 4 x 4 a face, at most kMaxGrid x kMaxGrid): a cell's
  // patch is then a few region widths from any direction of the cell. Each cell is located by a
  // walk from its neighbour's patch, so the grid costs a few steps per cell.
  const double per_face = static_cast<double>(patches_.size()) / 6.0;
  grid_ = std::clamp(static_cast<int>(std::ceil(std::sqrt(per_face))), 4, kMaxGrid);
  start_cells_.assign(static_cast<std::size_t>(6 * grid_ * grid_), 0);
  int previous = coldStartPatch(Eigen::Vector3d::UnitX());
  for (int face = 0; face < 6; ++face) {
    const int axis = face / 2;
    const double sign = face % 2 ? -1.0 : 1.0;
    for (int i = 0; i < grid_; ++i) {
      for (int jj = 0; jj < grid_; ++jj) {
        const int j = i % 2 ? grid_ - 1 - jj : jj;  // boustrophedon: each cell next to the last
        Eigen::Vector3d v;
        v[axis] = sign;
        v[(axis + 1) % 3] = (2.0 * i + 1.0) / grid_ - 1.0;
        v[(axis + 2) % 3] = (2.0 * j + 1.0) / grid_ - 1.0;
        v.normalize();
        previous = walkFrom(v, previous, kMaxWalkSteps, nullptr);
        if (previous < 0) previous = bruteForcePatch(v);
        start_cells_[static_cast<std::size_t>((face * grid_ + i) * grid_ + j)] = previous;
      }
    }
  }
}

std::vector<Eigen::Vector3d> StpBv::vertices() const {
  std::vector<Eigen::Vector3d> out;
  out.reserve(description_.small_spheres.size());
  for (const auto& s : description_.small_spheres)
    out.push_back(s.center);
  return out;
}

double StpBv::largestSagitta() const {
  double largest = 0.0;
  for (const auto& big : description_.big_spheres) {
    const Eigen::Vector3d& a = big.vertices[0];
    const Eigen::Vector3d ab = big.vertices[1] - a;
    const Eigen::Vector3d ac = big.vertices[2] - a;
    const Eigen::Vector3d n = ab.cross(ac);
    const double n2 = n.squaredNorm();
    if (n2 <= 0.0) continue;
    const double circumradius =
        ((ac.squaredNorm() * n.cross(ab) + ab.squaredNorm() * ac.cross(n)) / (2.0 * n2)).norm();
    const double core_rho = big.radius - description_.r;
    const double clamped = std::min(circumradius, core_rho);
    largest = std::max(largest, core_rho - std::sqrt(core_rho * core_rho - clamped * clamped));
  }
  // A torus bulges over its edge by the sagitta of its generating arc, rho - circle radius (at
  // most its faces' sagitta; it matters alone for a spindle, which has no face).
  for (const auto& torus : description_.tori)
    if (torus.real)
      largest = std::max(largest, torus.sphere_radius - description_.r - torus.circle_radius);
  return std::max(largest, 0.0);
}

inline Eigen::Vector3d StpBv::patchSupport(const Patch& patch, const Eigen::Vector3d& v) const {
  switch (patch.kind) {
    case Kind::kSmallSphere:
      return patch.center;
    case Kind::kBigSphere:
      return patch.center + patch.core_radius * v;
    case Kind::kTorus: {
      // The generating sphere whose centre on the circle is opposite to v's component
      // orthogonal to the axis (METHOD.md §1: c + rho_t w/|w| + R v, here with the core radius).
      const Eigen::Vector3d w = patch.axis * patch.axis.dot(v) - v;
      const double w_norm = w.norm();
      Eigen::Vector3d point = patch.center + patch.core_radius * v;
      if (w_norm > 0.0) point += (patch.circle_radius / w_norm) * w;
      return point;
    }
  }
  return patch.center;
}

int StpBv::coldStartPatch(const Eigen::Vector3d& v) const {
  // The small sphere of the vertex farthest along v: its region is at most a few patches away.
  int best = 0;
  double best_height = -std::numeric_limits<double>::infinity();
  const int small_count = static_cast<int>(description_.small_spheres.size());
  for (int s = 0; s < small_count; ++s) {
    const double height = patches_[static_cast<std::size_t>(s)].center.dot(v);
    if (height > best_height) {
      best_height = height;
      best = s;
    }
  }
  return best;
}

int StpBv::bruteForcePatch(const Eigen::Vector3d& v) const {
  // The patch whose largest limit violation is smallest (0 or less: v is in its region).
  int best = 0;
  double best_violation = std::numeric_limits<double>::infinity();
  const int count = static_cast<int>(patches_.size());
  for (int id = 0; id < count; ++id) {
    const Patch& patch = patches_[static_cast<std::size_t>(id)];
    double worst = -std::numeric_limits<double>::infinity();
    const Limit* limit = limits_.data() + patch.first_limit;
    for (int k = 0; k < patch.limit_count; ++k)
      worst = std::max(worst, limit[k].threshold - limit[k].axis.dot(v));
    if (worst < best_violation) {
      best_violation = worst;
      best = id;
      if (worst <= 0.0) break;
    }
  }
  return best;
}

int StpBv::locatePatch(const Eigen::Vector3d& v, int hint, int* steps) const {
  // From the hint when v is near its region (the warm case: 1-3 steps); otherwise, or when that
  // walk takes more than kWarmWalkSteps (EPA's and cold GJK's directions jump across the body),
  // from the grid cell of v; the brute-force scan only when both walks fail.
  const bool warm = hint >= 0 && hint < static_cast<int>(patches_.size());
  int walked = 0;
  if (warm) {
    const int id = walkFrom(v, hint, kWarmWalkSteps, &walked);
    if (id >= 0) {
      if (steps != nullptr) *steps = walked;
      return id;
    }
  }
  int more = 0;
  const int id =
      walkFrom(v, start_cells_[static_cast<std::size_t>(gridCell(v))], kMaxWalkSteps, &more);
  if (id >= 0) {
    if (steps != nullptr) *steps = walked + more;
    return id;
  }
  if (steps != nullptr) *steps = -1;
  return bruteForcePatch(v);
}

int StpBv::walkFrom(const Eigen::Vector3d& v, int id, int max_steps, int* steps) const {
  const Patch& start = patches_[static_cast<std::size_t>(id)];
  const Limit* limit = limits_.data() + start.first_limit;
  int count = start.limit_count;
  for (int step = 1; step <= max_steps; ++step) {
    double worst = kRegionTolerance;
    int across = -1;
    for (int k = 0; k < count; ++k) {
      const double violation = limit[k].threshold - limit[k].axis.dot(v);
      if (violation > worst) {
        worst = violation;
        across = k;
      }
    }
    if (across < 0) {
      if (steps != nullptr) *steps = step;
      return id;
    }
    const Limit& crossed = limit[across];
    id = crossed.next;
    count = crossed.next_count;
    limit = limits_.data() + crossed.next_first;
  }
  if (steps != nullptr) *steps = max_steps;
  return -1;
}

Eigen::Vector3d StpBv::coreSupport(const Eigen::Vector3d& direction, SupportHint& hint) const {
  const int id = locatePatch(direction, hint.feature, nullptr);
  hint.feature = id;
  return patchSupport(patches_[static_cast<std::size_t>(id)], direction);
}

bool StpBv::coreCentreCircle(const SupportHint& hint, CentreCircle& circle) const {
  if (hint.feature < 0 || hint.feature >= patchCount()) return false;
  const Patch& patch = patches_[static_cast<std::size_t>(hint.feature)];
  circle.centre = patch.center;
  circle.axis = patch.axis;
  circle.radius = patch.kind == Kind::kTorus ? patch.circle_radius : 0.0;
  return true;
}

bool StpBv::coreSupportOnHintPatch(const Eigen::Vector3d& direction, const SupportHint& hint,
                                   Eigen::Vector3d& support) const {
  if (hint.feature < 0 || hint.feature >= patchCount()) return false;
  // A walk of one step answers only when the direction lies in the hint's region.
  if (walkFrom(direction, hint.feature, 1, nullptr) < 0) return false;
  support = patchSupport(patches_[static_cast<std::size_t>(hint.feature)], direction);
  return true;
}

Eigen::Vector3d StpBv::coreSupportBruteForce(const Eigen::Vector3d& direction, int* patch) const {
  const int id = bruteForcePatch(direction);
  if (patch != nullptr) *patch = id;
  return patchSupport(patches_[static_cast<std::size_t>(id)], direction);
}

}  // namespace clearance::geometry
