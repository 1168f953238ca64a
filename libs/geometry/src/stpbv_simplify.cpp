#include "clearance/geometry/stpbv_simplify.hpp"

#include <algorithm>
#include <cmath>
#include <optional>
#include <string>

#include "clearance/geometry/convex_hull.hpp"
#include "clearance/geometry/distance.hpp"
#include "clearance/geometry/error.hpp"
#include "clearance/geometry/shapes.hpp"

namespace clearance::geometry {
namespace {

/// Points of the seed, by farthest-point sampling.
constexpr int kSeedVertices = 16;
/// ... or one point in this many, whichever is more: fewer rounds on large bodies.
constexpr int kSeedShare = 8;
/// The share of the outside points (farthest first) that join Q each round.
constexpr double kJoinShare = 0.25;
/// A point counts as inside when its signed distance to the check body is at most this (m):
/// the check body is built from Q, so a point of Q itself is on its surface.
constexpr double kInsideTolerance = 1e-9;

/// Sagitta of a chord of length l on a circle of radius rho.
double sagitta(double rho, double l) {
  const double half = 0.5 * l;
  return rho - std::sqrt(std::max(0.0, rho * rho - half * half));
}

}  // namespace

StpBv simplifyStpBv(const std::vector<Eigen::Vector3d>& points, const StpBvOptions& options,
                    const StpBvSimplifyOptions& simplify, StpBvSimplifyReport* report) {
  if (!(simplify.max_error > 0.0) || !std::isfinite(simplify.max_error))
    throw GeometryError("simplifyStpBv: max_error must be positive, got " +
                        std::to_string(simplify.max_error));
  const ConvexHull hull = computeConvexHull(points);
  const std::vector<Eigen::Vector3d>& P = hull.vertices;
  if (P.empty()) throw GeometryError("simplifyStpBv: no points");
  const BoundingSphere enclosing = smallestEnclosingSphere(P);
  const double diameter = 2.0 * enclosing.radius;
  // The R buildStpBv uses (it enlarges R for a body too large for it, when allowed).
  const double R = bigRadiusFor(enclosing.radius, options);
  const double rho = R - options.r;
  // e1: the largest growth of r whose support bound stays within max_error (bisection; the
  // bound is increasing in e1).
  const auto bound = [&](double e1) {
    if (0.5 * diameter >= rho - e1) return 1e300;
    return e1 + sagitta(rho - e1, diameter) - sagitta(rho, diameter);
  };
  double lo = 0.0, hi = simplify.max_error;
  for (int i = 0; i < 60; ++i) {
    const double mid = 0.5 * (lo + hi);
    (bound(mid) <= simplify.max_error ? lo : hi) = mid;
  }
  const double e1 = lo;
  if (!(e1 > 0.0) || options.r + e1 >= R)
    throw GeometryError("simplifyStpBv: max_error " + std::to_string(simplify.max_error) +
                        " m leaves no room to grow the small radius " + std::to_string(options.r) +
                        " m below R = " + std::to_string(R) + " m");

  // Seed: farthest-point sampling from the point farthest from the centre.
  std::vector<char> in_q(P.size(), 0);
  std::vector<Eigen::Vector3d> Q;
  std::vector<double> to_q(P.size(), 1e300);
  std::size_t next = 0;
  for (std::size_t i = 0; i < P.size(); ++i)
    if ((P[i] - enclosing.center).norm() > (P[next] - enclosing.center).norm()) next = i;
  const int seed =
      std::min<int>(std::max<int>(kSeedVertices, static_cast<int>(P.size()) / kSeedShare),
                    static_cast<int>(P.size()));
  for (int k = 0; k < seed; ++k) {
    in_q[next] = 1;
    Q.push_back(P[next]);
    std::size_t far = next;
    for (std::size_t i = 0; i < P.size(); ++i) {
      to_q[i] = std::min(to_q[i], (P[i] - P[next]).norm());
      if (!in_q[i] && (in_q[far] || to_q[i] > to_q[far])) far = i;
    }
    next = far;
  }

  // Grow Q until every point is within e1 of the ball hull of Q of radius rho − e1.
  const Sphere probe(kInsideTolerance);
  const Eigen::Isometry3d identity = Eigen::Isometry3d::Identity();
  int rounds = 0;
  std::vector<std::pair<double, std::size_t>> outside;
  // A subset can be degenerate where the whole set is not (co-spherical points of a mesh that
  // the points between them kept apart): the points farthest from Q then join it, down to Q = P.
  const auto growOnFailure = [&]() {
    std::vector<std::pair<double, std::size_t>> rest;
    for (std::size_t i = 0; i < P.size(); ++i) {
      if (in_q[i]) continue;
      double nearest = 1e300;
      for (const auto& q : Q)
        nearest = std::min(nearest, (P[i] - q).squaredNorm());
      rest.emplace_back(nearest, i);
    }
    if (rest.empty()) return false;
    std::sort(rest.begin(), rest.end(), std::greater<>());
    const std::size_t join = std::max<std::size_t>(1, rest.size() / 4);
    for (std::size_t k = 0; k < join; ++k) {
      in_q[rest[k].second] = 1;
      Q.push_back(P[rest[k].second]);
    }
    return true;
  };
  while (true) {
    ++rounds;
    std::optional<StpBv> built;
    try {
      built.emplace(buildStpBv(Q, {e1, rho, false}));
    } catch (const GeometryError&) {
      if (!growOnFailure()) throw;
      continue;
    }
    const StpBv& check = *built;
    outside.clear();
    DistanceCache cache;
    for (std::size_t i = 0; i < P.size(); ++i) {
      if (in_q[i]) continue;
      Eigen::Isometry3d at = Eigen::Isometry3d::Identity();
      at.translation() = P[i];
      const DistanceResult d = computeDistance(probe, at, check, identity, cache);
      if (d.distance + kInsideTolerance > kInsideTolerance) outside.emplace_back(d.distance, i);
    }
    if (outside.empty()) break;
    std::sort(outside.begin(), outside.end(), std::greater<>());
    const std::size_t join =
        std::max<std::size_t>(1, static_cast<std::size_t>(kJoinShare * outside.size()));
    for (std::size_t k = 0; k < join; ++k) {
      in_q[outside[k].second] = 1;
      Q.push_back(P[outside[k].second]);
    }
  }
  std::optional<StpBv> result;
  while (!result) {
    try {
      result.emplace(buildStpBv(Q, {options.r + e1, R, false}));
    } catch (const GeometryError&) {
      // Q grows, never shrinks: every point of P stays within e1 of the ball hull of Q.
      if (!growOnFailure()) throw;
    }
  }
  StpBv simplified = std::move(*result);
  if (report) {
    report->hull_vertices = static_cast<int>(P.size());
    report->vertices = static_cast<int>(Q.size());
    report->max_vertices_met =
        simplify.max_vertices <= 0 || static_cast<int>(Q.size()) <= simplify.max_vertices;
    report->grown_radius = e1;
    report->bound = bound(e1);
    report->rounds = rounds;
  }
  return simplified;
}

}  // namespace clearance::geometry
