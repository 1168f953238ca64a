// STP-BV builder: ball hull by gift-wrapping, then patches (METHOD.md §1).
//
// Notation: rho = R - r is the ball-hull radius. A *face* is a set of (at least three) points on
// one sphere of radius rho whose ball contains every point; its vertices form a convex polygon on
// that sphere (co-spherical points are one face). Across each polygon edge (u, v), the neighbour
// face is found by rotating the ball about the edge: its centre moves on the edge's circle of
// centres (centre (u + v)/2, axis along u - v, radius sqrt(rho^2 - l^2/4)) away from the current
// face, until the ball is about to lose a point; that point (and any other on the new sphere)
// joins u and v on the new face.

#include "clearance/geometry/stpbv_builder.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <deque>
#include <limits>
#include <map>
#include <numeric>
#include <sstream>
#include <string>
#include <tuple>
#include <utility>

#include "clearance/geometry/convex_hull.hpp"
#include "clearance/geometry/error.hpp"

namespace clearance::geometry {
namespace {

/// A point outside a face's ball by more than this fraction of rho means the gift-wrapping went
/// wrong (a bug or input beyond double precision); reported instead of building a wrong volume.
constexpr double kContainmentRelativeTolerance = 1e-6;

/// 2D cross products (gnomonic plane, dimensionless) below this fraction of the face's squared
/// extent there count as collinear when ordering a face's polygon; such middle points lie on an
/// edge arc and get no patch of their own. Relative, so that the test does not depend on the
/// body's size: an absolute 1e-12 made every corner of a 0.5 mm float32 cylinder of 720 segments
/// (gnomonic extent ~1e-3 at rho = 1 m, cross products ~1e-11) "collinear".
constexpr double kPolygonCollinearTolerance = 1e-10;

/// A member of the current face that would stop the rotation after a turn of at most this many
/// co-sphericity tolerances (radians) is part of the current face, not of the next one.
constexpr double kSameFaceTurnFactor = 100.0;
/// rotateAboutEdge's pruning: the points of smallest bound evaluated first (16 was the fastest on
/// a 5000-point float32 ellipsoid: 0.60 s, against 0.83 s with 8 and 0.80 s with 32), and the
/// margin (rad) by which a point's lower bound must pass the best leave found before it is skipped.
constexpr std::size_t kPruneSeeds = 16;
constexpr double kPruneMargin = 1e-9;

constexpr double kPi = 3.14159265358979323846;

std::string str(double value) {
  std::ostringstream out;
  out.precision(9);
  out << value;
  return out.str();
}

struct Face {
  Eigen::Vector3d center;    ///< ball centre, at rho from every vertex
  std::vector<int> members;  ///< every point on the sphere (within tolerance)
  std::vector<int> polygon;  ///< the face's vertices, CCW seen from outside
  /// Across polygon edge k (polygon[k] -> polygon[k+1]): the neighbour face and the index of the
  /// same edge, reversed, in its polygon.
  std::vector<int> twin_face;
  std::vector<int> twin_edge;
};

/// A directed face edge (u, v) and the side of the points' plane its face's centre is on. For a
/// flat point set the same pair of points bounds two faces on each side (the top and bottom
/// surfaces), so the side tells them apart; for a solid set the side is always 0.
using EdgeKey = std::tuple<int, int, int>;

class BallHullWrapper {
 public:
  /// `plane_normal` is the normal of the points' plane for a flat set, zero otherwise.
  BallHullWrapper(const std::vector<Eigen::Vector3d>& points, double rho,
                  const Eigen::Vector3d& enclosing_center, const Eigen::Vector3d& plane_normal,
                  double relative_tolerance)
      : p_(points),
        rho_(rho),
        inner_(enclosing_center),
        plane_normal_(plane_normal),
        tolerance_(relative_tolerance) {}

  /// Runs the gift-wrapping; afterwards faces() holds every face with its neighbours.
  void run() {
    addFace(firstFace());
    std::deque<std::pair<int, int>> pending;  // (face, polygon edge index)
    auto push_edges = [&](int f) {
      for (std::size_t k = 0; k < faces_[static_cast<std::size_t>(f)].polygon.size(); ++k)
        pending.emplace_back(f, static_cast<int>(k));
    };
    push_edges(0);
    while (!pending.empty()) {
      const auto [f, k] = pending.front();
      pending.pop_front();
      if (face(f).twin_face[static_cast<std::size_t>(k)] >= 0) continue;  // already paired
      const std::vector<int>& polygon = face(f).polygon;
      const int u = polygon[static_cast<std::size_t>(k)];
      const int v = polygon[(static_cast<std::size_t>(k) + 1) % polygon.size()];
      Face next = rotateAcross(face(f), u, v);
      const EdgeKey back{v, u, sideOf(next.center)};
      const bool known = edge_index_.count(back) != 0;
      const int g = known ? edge_index_.at(back).first : addFace(std::move(next));
      if (edge_index_.count(back) == 0 || edge_index_.at(back).first != g)
        throw GeometryError("buildStpBv: the face across edge (" + std::to_string(u) + ", " +
                            std::to_string(v) + ") does not contain it (co-sphericity tolerance " +
                            str(tolerance_) + ")");
      const int k_back = edge_index_.at(back).second;
      if (face(g).twin_face[static_cast<std::size_t>(k_back)] >= 0)
        throw GeometryError("buildStpBv: edge (" + std::to_string(v) + ", " + std::to_string(u) +
                            ") has two neighbours (co-sphericity tolerance " + str(tolerance_) +
                            ")");
      faces_[static_cast<std::size_t>(f)].twin_face[static_cast<std::size_t>(k)] = g;
      faces_[static_cast<std::size_t>(f)].twin_edge[static_cast<std::size_t>(k)] = k_back;
      faces_[static_cast<std::size_t>(g)].twin_face[static_cast<std::size_t>(k_back)] = f;
      faces_[static_cast<std::size_t>(g)].twin_edge[static_cast<std::size_t>(k_back)] = k;
      if (!known) push_edges(g);
    }
  }

  const std::vector<Face>& faces() const { return faces_; }

 private:
  /// Every point within rho (1 + tolerance) of `center`; throws otherwise.
  void checkContainment(const Eigen::Vector3d& center) const {
    const double limit = rho_ * (1.0 + kContainmentRelativeTolerance);
    for (std::size_t q = 0; q < p_.size(); ++q)
      if ((p_[q] - center).norm() > limit)
        throw GeometryError("buildStpBv: internal error, point " + std::to_string(q) +
                            " is outside a ball-hull face's ball by " +
                            str((p_[q] - center).norm() - rho_) + " m");
  }

  /// The face of the ball centred at `center`: its members and their convex polygon.
  Face makeFace(const Eigen::Vector3d& center, std::initializer_list<int> forced) const {
    // One pass over the points in squared distances: the containment check and the members.
    const double limit = rho_ * (1.0 + kContainmentRelativeTolerance);
    const double on_sphere = rho_ * (1.0 - tolerance_);
    const double limit2 = limit * limit, on_sphere2 = on_sphere * on_sphere;
    Face face;
    face.center = center;
    for (std::size_t q = 0; q < p_.size(); ++q) {
      const double d2 = (p_[q] - center).squaredNorm();
      if (d2 > limit2) checkContainment(center);  // throws, naming the point
      const bool is_forced =
          std::find(forced.begin(), forced.end(), static_cast<int>(q)) != forced.end();
      if (is_forced || d2 >= on_sphere2) face.members.push_back(static_cast<int>(q));
    }
    // Gnomonic projection about the direction from the centre toward the points' enclosing
    // centre: every member is within 90 degrees of it (the members lie in a cap of chord radius
    // below rho), and great circles project to lines, so the spherical polygon is a planar one.
    const Eigen::Vector3d axis = (inner_ - center).normalized();
    const Eigen::Vector3d e_u = axis.unitOrthogonal();
    const Eigen::Vector3d e_v = axis.cross(e_u);
    std::vector<Eigen::Vector2d> planar;
    for (int m : face.members) {
      const Eigen::Vector3d d = p_[static_cast<std::size_t>(m)] - center;
      const double height = d.dot(axis);
      planar.emplace_back(d.dot(e_u) / height, d.dot(e_v) / height);
    }
    std::vector<int> order(planar.size());
    std::iota(order.begin(), order.end(), 0);
    std::sort(order.begin(), order.end(), [&](int a, int b) {
      const auto& pa = planar[static_cast<std::size_t>(a)];
      const auto& pb = planar[static_cast<std::size_t>(b)];
      return pa.x() < pb.x() || (pa.x() == pb.x() && pa.y() < pb.y());
    });
    auto cross = [&](int o, int a, int b) {
      const Eigen::Vector2d oa =
          planar[static_cast<std::size_t>(a)] - planar[static_cast<std::size_t>(o)];
      const Eigen::Vector2d ob =
          planar[static_cast<std::size_t>(b)] - planar[static_cast<std::size_t>(o)];
      return oa.x() * ob.y() - oa.y() * ob.x();
    };
    double extent2 = 0.0;
    for (const Eigen::Vector2d& q : planar)
      extent2 = std::max(extent2, (q - planar.front()).squaredNorm());
    const double collinear = kPolygonCollinearTolerance * extent2;
    std::vector<int> chain(2 * order.size() + 1);
    std::size_t k = 0;
    for (int index : order) {
      while (k >= 2 && cross(chain[k - 2], chain[k - 1], index) <= collinear)
        --k;
      chain[k++] = index;
    }
    const std::size_t lower = k + 1;
    for (auto it = order.rbegin() + 1; it != order.rend(); ++it) {
      while (k >= lower && cross(chain[k - 2], chain[k - 1], *it) <= collinear)
        --k;
      chain[k++] = *it;
    }
    chain.resize(k - 1);
    if (chain.size() < 3)
      throw GeometryError("buildStpBv: internal error, a ball-hull face has fewer than 3 corners");
    for (int c : chain)
      face.polygon.push_back(face.members[static_cast<std::size_t>(c)]);
    return face;
  }

  const Face& face(int f) const { return faces_[static_cast<std::size_t>(f)]; }

  int sideOf(const Eigen::Vector3d& center) const {
    const double offset = (center - inner_).dot(plane_normal_);
    return offset > 0.0 ? 1 : (offset < 0.0 ? -1 : 0);
  }

  int addFace(Face face) {
    const int id = static_cast<int>(faces_.size());
    const std::size_t n = face.polygon.size();
    const int side = sideOf(face.center);
    face.twin_face.assign(n, -1);
    face.twin_edge.assign(n, -1);
    for (std::size_t k = 0; k < n; ++k) {
      const EdgeKey edge{face.polygon[k], face.polygon[(k + 1) % n], side};
      if (edge_index_.count(edge) != 0)
        throw GeometryError(
            "buildStpBv: two ball-hull faces claim edge (" + std::to_string(std::get<0>(edge)) +
            ", " + std::to_string(std::get<1>(edge)) +
            "); the points are co-spherical to about the tolerance " + str(tolerance_));
      edge_index_[edge] = {id, static_cast<int>(k)};
    }
    faces_.push_back(std::move(face));
    return id;
  }

  /// Rotates the ball whose sphere passes through p_u and p_v, centre `start`, about the edge,
  /// toward `toward` (a point on the side the centre moves to); returns the centre where the ball
  /// is about to lose a point. `excluded` are the current face's members (candidates too: when
  /// every point is on one sphere the next face has the same points).
  Eigen::Vector3d rotateAboutEdge(int u, int v, const Eigen::Vector3d& start,
                                  const Eigen::Vector3d& toward,
                                  const std::vector<int>& excluded) const {
    const Eigen::Vector3d& pu = p_[static_cast<std::size_t>(u)];
    const Eigen::Vector3d& pv = p_[static_cast<std::size_t>(v)];
    const Eigen::Vector3d mid = (pu + pv) / 2.0;
    const double length = (pv - pu).norm();
    const Eigen::Vector3d axis = (pv - pu) / length;
    const double circle = std::sqrt(std::max(0.0, rho_ * rho_ - length * length / 4.0));
    Eigen::Vector3d e1 = start - mid;
    e1 -= axis * axis.dot(e1);
    e1.normalize();
    Eigen::Vector3d e2 = axis.cross(e1);
    if (e2.dot(toward - mid) < 0.0) e2 = -e2;
    // Point q stays in the ball centred at mid + circle (cos t e1 + sin t e2) while
    // x cos t + y sin t >= k_q (x, y its coordinates along e1, e2), i.e. while
    // |t - phi| <= alpha with phi = atan2(y, x), cos alpha = k_q / hypot(x, y). It leaves at
    // t = phi + alpha.
    //
    // Pruning (exact: it skips only points that cannot leave first). With D(t) = |q − c(t)|,
    // D² = |d|² + circle² − 2 circle (x cos t + y sin t), so |dD²/dt| ≤ 2 circle hypot(x, y) ≤
    // 2 circle |d|: a point inside the starting ball (D0 < ρ) stays inside while
    // t < (ρ² − D0²) / (2 circle |d|). A first pass takes each point's key (ρ² − D0²)² / |d|²
    // (the bound squared, times 4 circle²; no root) and evaluates the kPruneSeeds smallest
    // exactly; the second evaluates only the points whose bound is below the best leave found,
    // by kPruneMargin (rad, far above the rounding of either side).
    double best = 2.0 * kPi + 1.0;
    const auto leaveOf = [&](std::size_t q) {
      const int qi = static_cast<int>(q);
      if (qi == u || qi == v) return 2.0 * kPi + 1.0;
      const bool member = std::find(excluded.begin(), excluded.end(), qi) != excluded.end();
      const Eigen::Vector3d d = p_[q] - mid;
      const double x = d.dot(e1);
      const double y = d.dot(e2);
      const double s = std::hypot(x, y);
      const double k = (d.squaredNorm() + circle * circle - rho_ * rho_) / (2.0 * circle);
      if (k <= -s) return 2.0 * kPi + 1.0;  // inside for every angle (on the segment [u, v])
      const double alpha = std::acos(std::clamp(k / s, -1.0, 1.0));
      const double leave = std::max(0.0, std::atan2(y, x) + alpha);
      // A member of the current face leaves at 2 alpha > 0 (it is on the inner side of the edge);
      // a turn within the co-sphericity tolerance would only find the current face again.
      if (member && leave <= kSameFaceTurnFactor * tolerance_) return 2.0 * kPi + 1.0;
      return leave;
    };
    const std::size_t n = p_.size();
    const double rho2 = rho_ * rho_;
    key_.resize(n);
    std::array<std::size_t, kPruneSeeds> seeds{};
    std::array<double, kPruneSeeds> seed_key;
    seed_key.fill(std::numeric_limits<double>::infinity());
    for (std::size_t q = 0; q < n; ++q) {
      const double room = rho2 - (p_[q] - start).squaredNorm();
      const double d2 = (p_[q] - mid).squaredNorm();
      // No bound for a point on or outside the starting sphere, or at the edge's midpoint.
      const double key = room > 0.0 && d2 > 0.0 ? room * room / d2 : 0.0;
      key_[q] = key;
      if (key >= seed_key.back()) continue;
      std::size_t at = kPruneSeeds - 1;  // insertion into the sorted seeds
      while (at > 0 && seed_key[at - 1] > key) {
        seed_key[at] = seed_key[at - 1];
        seeds[at] = seeds[at - 1];
        --at;
      }
      seed_key[at] = key;
      seeds[at] = q;
    }
    for (std::size_t i = 0; i < kPruneSeeds && i < n; ++i)
      if (std::isfinite(seed_key[i])) best = std::min(best, leaveOf(seeds[i]));
    const double scale = 4.0 * circle * circle;
    double threshold = scale * (best + kPruneMargin) * (best + kPruneMargin);
    for (std::size_t q = 0; q < n; ++q) {
      if (key_[q] >= threshold && circle > 0.0) continue;
      const double leave = leaveOf(q);
      if (leave < best) {
        best = leave;
        threshold = scale * (best + kPruneMargin) * (best + kPruneMargin);
      }
    }
    if (best > 2.0 * kPi)
      throw GeometryError("buildStpBv: internal error, the ball rotating about edge (" +
                          std::to_string(u) + ", " + std::to_string(v) + ") never stops");
    return mid + circle * (std::cos(best) * e1 + std::sin(best) * e2);
  }

  Face rotateAcross(const Face& face, int u, int v) const {
    Eigen::Vector3d inside = Eigen::Vector3d::Zero();
    for (int m : face.polygon)
      inside += p_[static_cast<std::size_t>(m)];
    inside /= static_cast<double>(face.polygon.size());
    const Eigen::Vector3d center = rotateAboutEdge(u, v, face.center, inside, face.members);
    return makeFace(center, {u, v});
  }

  /// The first face: a ball of radius rho about the enclosing centre holds every point strictly;
  /// it is translated until it touches a point, turned about that point until it touches a second
  /// one, then rotated about those two until it touches a third.
  Face firstFace() const {
    const Eigen::Vector3d direction = Eigen::Vector3d::UnitZ();  // any direction works
    double t_first = std::numeric_limits<double>::infinity();
    int first = 0;
    for (std::size_t q = 0; q < p_.size(); ++q) {
      const Eigen::Vector3d w = p_[q] - inner_;
      const double b = w.dot(direction);
      const double t = b + std::sqrt(std::max(0.0, b * b - w.squaredNorm() + rho_ * rho_));
      if (t < t_first) {
        t_first = t;
        first = static_cast<int>(q);
      }
    }
    const Eigen::Vector3d c1 = inner_ + t_first * direction;
    const Eigen::Vector3d& p1 = p_[static_cast<std::size_t>(first)];
    // Turn: the centre is p1 - rho n with n in the normal cone of p1, where every q satisfies
    // a_q·n >= c_q (a_q = (p1 - q)/l, c_q = l/(2 rho)); move n on a great circle until the first
    // of these constraints becomes active.
    const Eigen::Vector3d n0 = (p1 - c1).normalized();
    const Eigen::Vector3d tangent = n0.unitOrthogonal();
    double best = 2.0 * kPi + 1.0;
    int second = -1;
    for (std::size_t q = 0; q < p_.size(); ++q) {
      if (static_cast<int>(q) == first) continue;
      const Eigen::Vector3d diff = p1 - p_[q];
      const double l = diff.norm();
      if (l <= 0.0) continue;
      const Eigen::Vector3d a = diff / l;
      const double c = l / (2.0 * rho_);
      const double x = a.dot(n0);
      const double y = a.dot(tangent);
      const double s = std::hypot(x, y);
      const double alpha = std::acos(std::clamp(c / s, -1.0, 1.0));
      const double leave = std::max(0.0, std::atan2(y, x) + alpha);
      if (leave < best) {
        best = leave;
        second = static_cast<int>(q);
      }
    }
    if (second < 0) throw GeometryError("buildStpBv: internal error, no second ball-hull vertex");
    const Eigen::Vector3d n2 = std::cos(best) * n0 + std::sin(best) * tangent;
    const Eigen::Vector3d c2 = p1 - rho_ * n2;
    // Rotate about (first, second) in either sense; points already on the sphere stop it at once.
    const Eigen::Vector3d axis = (p_[static_cast<std::size_t>(second)] - p1).normalized();
    const Eigen::Vector3d toward = c2 + axis.cross(c2 - p1);
    const Eigen::Vector3d c3 = rotateAboutEdge(first, second, c2, toward, {});
    return makeFace(c3, {first, second});
  }

  const std::vector<Eigen::Vector3d>& p_;
  const double rho_;
  const Eigen::Vector3d inner_;
  const Eigen::Vector3d plane_normal_;
  const double tolerance_;
  mutable std::vector<double> key_;  // rotateAboutEdge's scratch: each point's pruning key
  std::vector<Face> faces_;
  std::map<EdgeKey, std::pair<int, int>> edge_index_;  // -> (face, polygon edge index)
};

StpBvConeLimit cone(const Eigen::Vector3d& from, const Eigen::Vector3d& to, double rho,
                    int neighbour) {
  const double l = (from - to).norm();
  return StpBvConeLimit{neighbour, l / (2.0 * rho), (from - to) / l};
}

/// The spindle of two points (ball hull of a segment): two small spheres and two half tori split
/// by a plane through the axis, so that every torus has the file layout's two plane limits.
void buildSpindle(const Eigen::Vector3d& p, const Eigen::Vector3d& q, double rho,
                  StpBvDescription& d) {
  const double l = (p - q).norm();
  const Eigen::Vector3d axis = (p - q) / l;
  const Eigen::Vector3d split = axis.unitOrthogonal();  // half torus 0: split·v >= 0
  const int torus0 = 2;
  const int torus1 = 3;
  d.small_spheres = {StpBvSmallSphere{d.r, p, {cone(p, q, rho, torus0), cone(p, q, rho, torus1)}},
                     StpBvSmallSphere{d.r, q, {cone(q, p, rho, torus0), cone(q, p, rho, torus1)}}};
  for (int half = 0; half < 2; ++half) {
    StpBvTorus torus;
    torus.real = true;
    torus.circle_radius = std::sqrt(std::max(0.0, rho * rho - l * l / 4.0));
    torus.sphere_radius = d.R;
    torus.center = (p + q) / 2.0;
    torus.axis = axis;
    torus.cones = {cone(p, q, rho, 0), cone(q, p, rho, 1)};
    // The torus is on the negative side of its planes: half 0 keeps split·v >= 0.
    const Eigen::Vector3d normal = half == 0 ? Eigen::Vector3d(-split) : split;
    const int other = half == 0 ? torus1 : torus0;
    torus.planes = {StpBvPlaneLimit{other, normal}, StpBvPlaneLimit{other, normal}};
    d.tori.push_back(torus);
  }
}

/// Patches of a ball hull given by its faces: small spheres of the used vertices, fan
/// triangulated big spheres, a real torus per edge and a degenerate one per fan diagonal.
void buildPatches(const std::vector<Eigen::Vector3d>& p, double rho, const std::vector<Face>& faces,
                  StpBvDescription& d, StpBvBuildReport& report) {
  // Small-sphere ids of the vertices on some face, in input order.
  std::vector<int> small_id(p.size(), -1);
  for (const auto& face : faces)
    for (int v : face.polygon)
      small_id[static_cast<std::size_t>(v)] = 0;
  int small_count = 0;
  for (auto& id : small_id)
    if (id == 0) id = small_count++;
  // Real tori: one per pair of twin face edges, numbered in the order the faces list them.
  // torus_of[f][k] is the torus of face f's edge k; torus_edge[t] = (face, edge) listing it first.
  std::vector<std::vector<int>> torus_of(faces.size());
  std::vector<std::pair<int, int>> torus_edge;
  for (std::size_t f = 0; f < faces.size(); ++f)
    torus_of[f].assign(faces[f].polygon.size(), -1);
  for (std::size_t f = 0; f < faces.size(); ++f)
    for (std::size_t k = 0; k < faces[f].polygon.size(); ++k) {
      if (torus_of[f][k] >= 0) continue;
      const int t = static_cast<int>(torus_edge.size());
      torus_of[f][k] = t;
      torus_of[static_cast<std::size_t>(faces[f].twin_face[k])]
              [static_cast<std::size_t>(faces[f].twin_edge[k])] = t;
      torus_edge.emplace_back(static_cast<int>(f), static_cast<int>(k));
    }
  int big_count = 0;
  for (const auto& face : faces)
    big_count += static_cast<int>(face.polygon.size()) - 2;
  const int torus_base = small_count + big_count;

  struct Side {
    int big_sphere = -1;
    Eigen::Vector3d normal = Eigen::Vector3d::Zero();
  };
  // side_of[f][k]: the triangle of face f that holds its edge k, and that plane's normal.
  std::vector<std::vector<Side>> side_of(faces.size());
  std::vector<StpBvTorus> degenerate;
  auto at = [&](int index) -> const Eigen::Vector3d& { return p[static_cast<std::size_t>(index)]; };
  auto unit_normal = [&](const Eigen::Vector3d& c, int a, int b) {
    return Eigen::Vector3d((at(a) - c).cross(at(b) - c).normalized());
  };
  for (std::size_t f = 0; f < faces.size(); ++f) {
    const Face& face = faces[f];
    const std::vector<int>& poly = face.polygon;
    const int m = static_cast<int>(poly.size());
    side_of[f].resize(poly.size());
    const int first_triangle = small_count + static_cast<int>(d.big_spheres.size());
    // Fan from poly[0]: triangle k - 1 = (poly[0], poly[k], poly[k+1]), k = 1 .. m-2.
    for (int k = 1; k + 1 < m; ++k) {
      const int id = first_triangle + (k - 1);
      const std::array<int, 3> corner_edge{0, k, k + 1};  // polygon index of each corner
      StpBvBigSphere big;
      big.radius = d.R;
      big.center = face.center;
      for (int c = 0; c < 3; ++c) {
        const int ia = corner_edge[static_cast<std::size_t>(c)];
        const int ib = corner_edge[static_cast<std::size_t>((c + 1) % 3)];
        const int a = poly[static_cast<std::size_t>(ia)];
        const int b = poly[static_cast<std::size_t>(ib)];
        big.vertices[static_cast<std::size_t>(c)] = at(a);
        const Eigen::Vector3d normal = unit_normal(face.center, a, b);
        // Polygon edge (ia -> ib) when ib follows ia around the polygon; otherwise a diagonal.
        const bool boundary = (ia + 1) % m == ib;
        int neighbour = -1;
        if (boundary) {
          neighbour = torus_base + torus_of[f][static_cast<std::size_t>(ia)];
          side_of[f][static_cast<std::size_t>(ia)] = Side{id, normal};
        } else {
          neighbour = c == 0 ? id - 1 : id + 1;  // the fan's neighbouring triangle
        }
        big.planes[static_cast<std::size_t>(c)] = StpBvPlaneLimit{neighbour, normal};
      }
      d.big_spheres.push_back(big);
      if (k >= 2) {  // diagonal (poly[0], poly[k]) between triangles id - 1 and id
        const int a = poly[0];
        const int b = poly[static_cast<std::size_t>(k)];
        const double l = (at(a) - at(b)).norm();
        StpBvTorus torus;
        torus.real = false;
        torus.circle_radius = std::sqrt(std::max(0.0, rho * rho - l * l / 4.0));
        torus.sphere_radius = d.R;
        torus.center = (at(a) + at(b)) / 2.0;
        torus.axis = (at(a) - at(b)) / l;
        torus.cones = {cone(at(a), at(b), rho, small_id[static_cast<std::size_t>(a)]),
                       cone(at(b), at(a), rho, small_id[static_cast<std::size_t>(b)])};
        torus.planes = {StpBvPlaneLimit{id - 1, unit_normal(face.center, b, a)},
                        StpBvPlaneLimit{id, unit_normal(face.center, a, b)}};
        degenerate.push_back(torus);
      }
    }
  }
  // Small spheres, real tori and the small spheres' cones toward them.
  d.small_spheres.resize(static_cast<std::size_t>(small_count));
  for (std::size_t v = 0; v < p.size(); ++v)
    if (small_id[v] >= 0) d.small_spheres[static_cast<std::size_t>(small_id[v])] = {d.r, p[v], {}};
  for (std::size_t t = 0; t < torus_edge.size(); ++t) {
    const auto [f, k] = torus_edge[t];
    const Face& face = faces[static_cast<std::size_t>(f)];
    const int u = face.polygon[static_cast<std::size_t>(k)];
    const int v = face.polygon[(static_cast<std::size_t>(k) + 1) % face.polygon.size()];
    const double l = (at(u) - at(v)).norm();
    StpBvTorus torus;
    torus.real = true;
    torus.circle_radius = std::sqrt(std::max(0.0, rho * rho - l * l / 4.0));
    torus.sphere_radius = d.R;
    torus.center = (at(u) + at(v)) / 2.0;
    torus.axis = (at(u) - at(v)) / l;
    const int su = small_id[static_cast<std::size_t>(u)];
    const int sv = small_id[static_cast<std::size_t>(v)];
    torus.cones = {cone(at(u), at(v), rho, su), cone(at(v), at(u), rho, sv)};
    const Side& a = side_of[static_cast<std::size_t>(f)][static_cast<std::size_t>(k)];
    const Side& b = side_of[static_cast<std::size_t>(face.twin_face[static_cast<std::size_t>(k)])]
                           [static_cast<std::size_t>(face.twin_edge[static_cast<std::size_t>(k)])];
    torus.planes = {StpBvPlaneLimit{a.big_sphere, a.normal},
                    StpBvPlaneLimit{b.big_sphere, b.normal}};
    d.tori.push_back(torus);
    const int torus_id = torus_base + static_cast<int>(t);
    d.small_spheres[static_cast<std::size_t>(su)].cones.push_back(
        cone(at(u), at(v), rho, torus_id));
    d.small_spheres[static_cast<std::size_t>(sv)].cones.push_back(
        cone(at(v), at(u), rho, torus_id));
  }
  d.tori.insert(d.tori.end(), degenerate.begin(), degenerate.end());

  report.faces = static_cast<int>(faces.size());
  report.merged_faces = static_cast<int>(std::count_if(
      faces.begin(), faces.end(), [](const Face& f) { return f.polygon.size() > 3; }));
}

/// The ball hull of `candidates` (not collinear) with radius R - r, and its patches into `d`:
/// the co-sphericity ladder, on the points as given or (`perturb`, solid sets only) moved by
/// the perturbation ladder. False (with the reasons appended to `failures`) when no rung closes
/// the faces up.
bool buildBallHull(const std::vector<Eigen::Vector3d>& candidates, double r, double R,
                   const BoundingSphere& enclosing, const Eigen::Vector3d& plane_normal,
                   bool perturb, StpBvDescription& d, StpBvBuildReport& report,
                   std::string& failures) {
  const double rho = R - r;
  d.r = r;
  d.R = R;
  // Co-sphericity is judged with a relative tolerance; points co-spherical to about that
  // tolerance could be judged differently from two faces, so retry with the next tolerance of
  // the ladder when the faces do not close up.
  const auto attempt = [&](const std::vector<Eigen::Vector3d>& vertices) {
    for (const double tolerance : kBallHullToleranceLadder) {
      try {
        BallHullWrapper wrapper(vertices, rho, enclosing.center, plane_normal, tolerance);
        wrapper.run();
        d.big_spheres.clear();
        d.tori.clear();
        d.small_spheres.clear();
        buildPatches(vertices, rho, wrapper.faces(), d, report);
        if (tolerance != kBallHullToleranceLadder.front())
          report.note += "co-sphericity tolerance " + str(tolerance) + " used. ";
        return true;
      } catch (const GeometryError& e) {
        failures += std::string(" [") + e.what() + "]";
      }
    }
    return false;
  };
  if (!perturb) return attempt(candidates);
  if (!plane_normal.isZero()) return false;
  // Near-ties no tolerance settles: general position by a bounded move (kPerturbationLadder).
  double scale = enclosing.radius;
  for (const Eigen::Vector3d& c : candidates)
    scale = std::max(scale, c.lpNorm<Eigen::Infinity>());
  for (const double fraction : kPerturbationLadder) {
    const double eps = fraction * scale;
    std::vector<Eigen::Vector3d> moved = candidates;
    for (std::size_t i = 0; i < moved.size(); ++i) {
      // A fixed direction per vertex (golden-ratio sequence on the sphere): reproducible.
      const double u = std::fmod(0.5 + 0.6180339887498949 * static_cast<double>(i), 1.0);
      const double w = std::fmod(0.5 + 0.7548776662466927 * static_cast<double>(i), 1.0);
      const double z = 2.0 * u - 1.0, a = 2.0 * kPi * w, s = std::sqrt(1.0 - z * z);
      moved[i] += eps * Eigen::Vector3d(s * std::cos(a), s * std::sin(a), z);
    }
    d.r = r + eps;
    d.R = R + eps;
    if (attempt(moved)) {
      report.perturbation = eps;
      report.note += "near-co-spherical points: hull vertices moved by at most " + str(eps) +
                     " m into general position, r and R grown by as much. ";
      return true;
    }
  }
  d.r = r;
  d.R = R;
  return false;
}

}  // namespace

StpBvDescription buildStpBvDescription(const std::vector<Eigen::Vector3d>& points,
                                       const StpBvOptions& options, StpBvBuildReport* report_out) {
  if (!(options.r > 0.0) || !std::isfinite(options.r))
    throw GeometryError("buildStpBv: r must be a positive finite length (m), got " +
                        str(options.r));
  if (!(options.R > options.r) || !std::isfinite(options.R))
    throw GeometryError("buildStpBv: R must be finite and larger than r = " + str(options.r) +
                        ", got " + str(options.R));
  if (points.empty()) throw GeometryError("buildStpBv: no points (expected at least one)");
  for (std::size_t i = 0; i < points.size(); ++i)
    if (!points[i].allFinite())
      throw GeometryError("buildStpBv: point " + std::to_string(i) +
                          " has a non-finite coordinate");

  StpBvBuildReport report;
  report.R_requested = options.R;
  const ConvexHull hull = computeConvexHull(points);
  const std::vector<Eigen::Vector3d>& candidates = hull.vertices;
  report.hull_vertices = static_cast<int>(candidates.size());
  const BoundingSphere enclosing = smallestEnclosingSphere(candidates);
  report.enclosing_radius = enclosing.radius;

  double R = options.R;
  if (enclosing.radius >= kMaxEnclosingRadiusFraction * (R - options.r)) {
    // (bigRadiusFor mirrors this choice)
    const double enlarged = options.r + kEnlargedRhoFactor * enclosing.radius;
    const std::string why = "the smallest enclosing radius " + str(enclosing.radius) +
                            " m is at least " + str(kMaxEnclosingRadiusFraction) +
                            " x (R - r) = " + str(kMaxEnclosingRadiusFraction * (R - options.r)) +
                            " m";
    if (!options.allow_larger_R)
      throw GeometryError("buildStpBv: the body is too large for R = " + str(R) + " m: " + why +
                          "; use R >= " + str(enlarged) + " m");
    report.R_enlarged = true;
    report.note = "R enlarged from " + str(R) + " to " + str(enlarged) + " m (r + " +
                  str(kEnlargedRhoFactor) + " x enclosing radius) because " + why + ". ";
    R = enlarged;
  }
  report.R_used = R;

  StpBvDescription d;
  d.r = options.r;
  d.R = R;
  if (candidates.size() == 1) {
    d.small_spheres.push_back(StpBvSmallSphere{d.r, candidates.front(), {}});
    report.note += "single point: a sphere of radius r.";
  } else if (candidates.size() == 2) {
    buildSpindle(candidates[0], candidates[1], R - options.r, d);
    report.note += "collinear points: a spindle (two small spheres, two half tori).";
  } else {
    Eigen::Vector3d plane_normal = Eigen::Vector3d::Zero();
    if (hull.volume <= 0.0) {
      report.note += "coplanar points: faces on both sides of the plane. ";
      plane_normal =
          (candidates[1] - candidates[0]).cross(candidates[2] - candidates[0]).normalized();
    }
    // At R: the points as given, then perturbed; only when neither builds, the same at the grown
    // R of kBigRadiusNudges (tried before the perturbation, the grown R moved the support of 25
    // of the sweep's first 9000 cases by more than 1e-5 m, up to 1.3 mm).
    std::string failures;
    bool built = false;
    for (const double nudge : kBigRadiusNudges) {
      const double R_try = R * (1.0 + nudge);
      for (const bool perturb : {false, true}) {
        built = buildBallHull(candidates, options.r, R_try, enclosing, plane_normal, perturb, d,
                              report, failures);
        if (built) break;
      }
      if (!built) continue;
      if (nudge > 0.0) {
        report.R_used = R_try;
        report.note +=
            "the ball-hull faces did not close up at R = " + str(R) +
            " m under any co-sphericity tolerance or perturbation; built with R = " + str(R_try) +
            " m (kBigRadiusNudges: tighter, every point still at depth >= r). ";
      }
      break;
    }
    if (!built) throw GeometryError("buildStpBv: the ball hull could not be built:" + failures);
  }
  report.small_spheres = static_cast<int>(d.small_spheres.size());
  report.big_spheres = static_cast<int>(d.big_spheres.size());
  report.real_tori = static_cast<int>(
      std::count_if(d.tori.begin(), d.tori.end(), [](const StpBvTorus& t) { return t.real; }));
  report.degenerate_tori = static_cast<int>(d.tori.size()) - report.real_tori;
  report.dropped_vertices = report.hull_vertices - report.small_spheres;
  while (!report.note.empty() && report.note.back() == ' ')
    report.note.pop_back();
  if (report_out != nullptr) *report_out = report;
  return d;
}

StpBv buildStpBv(const std::vector<Eigen::Vector3d>& points, const StpBvOptions& options,
                 StpBvBuildReport* report) {
  return StpBv(buildStpBvDescription(points, options, report));
}

double bigRadiusFor(double enclosing_radius, const StpBvOptions& options) {
  return enclosing_radius >= kMaxEnclosingRadiusFraction * (options.R - options.r) &&
                 options.allow_larger_R
             ? options.r + kEnlargedRhoFactor * enclosing_radius
             : options.R;
}

}  // namespace clearance::geometry
