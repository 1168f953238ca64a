// Bounded simplification (stpbv_simplify.hpp): in 10⁴ directions, the simplified body's support
// lies between the unsimplified one's and that plus max_error, on float32-rounded ellipsoids and
// a cylinder tessellation; fewer vertices; max_error wins over an unreachable max_vertices.

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <iostream>
#include <random>

#include "clearance/geometry/error.hpp"
#include "clearance/geometry/stpbv_simplify.hpp"

namespace cg = clearance::geometry;

namespace {

std::vector<Eigen::Vector3d> ellipsoid(int n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0), a(0.0, 2.0 * M_PI);
  std::vector<Eigen::Vector3d> points;
  for (int i = 0; i < n; ++i) {
    const double z = u(rng), t = a(rng), s = std::sqrt(1.0 - z * z);
    points.emplace_back(static_cast<float>(0.06 * s * std::cos(t) + 0.1),
                        static_cast<float>(0.035 * s * std::sin(t) - 0.02),
                        static_cast<float>(0.09 * z + 0.3));
  }
  return points;
}

std::vector<Eigen::Vector3d> cylinder(int segments) {
  std::vector<Eigen::Vector3d> points;
  for (int i = 0; i < segments; ++i) {
    const double t = 2.0 * M_PI * i / segments;
    for (double z : {-0.025, 0.025})
      points.emplace_back(static_cast<float>(0.1 + 0.04 * std::cos(t)),
                          static_cast<float>(-0.02 + 0.04 * std::sin(t)),
                          static_cast<float>(0.3 + z));
  }
  return points;
}

}  // namespace

TEST(StpBvSimplify, SupportStaysWithinTheBoundInTenThousandDirections) {
  const cg::StpBvOptions options{0.005, 1.0, true};
  std::mt19937 rng(11);
  std::normal_distribution<double> normal;
  for (const auto& [name, points, max_error] :
       {std::tuple{"ellipsoid 2000", ellipsoid(2000, 3), 0.002},
        std::tuple{"ellipsoid 500", ellipsoid(500, 4), 0.0005},
        std::tuple{"cylinder 256", cylinder(256), 0.001}}) {
    SCOPED_TRACE(name);
    const cg::StpBv original = cg::buildStpBv(points, options);
    cg::StpBvSimplifyReport report;
    const auto t0 = std::chrono::steady_clock::now();
    const cg::StpBv simplified = cg::simplifyStpBv(points, options, {max_error, 0}, &report);
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    EXPECT_LT(report.vertices, report.hull_vertices);
    EXPECT_LE(report.bound, max_error);
    double low = 1e300, high = -1e300;
    cg::SupportHint ho, hs;
    for (int k = 0; k < 10000; ++k) {
      const Eigen::Vector3d u = Eigen::Vector3d(normal(rng), normal(rng), normal(rng)).normalized();
      const double gap = u.dot(simplified.support(u, hs)) - u.dot(original.support(u, ho));
      low = std::min(low, gap);
      high = std::max(high, gap);
    }
    EXPECT_GE(low, -1e-10) << "the simplified body must contain the original";
    EXPECT_LE(high, max_error + 1e-10);
    std::cout << "[simplify] " << name << ": " << report.hull_vertices << " -> " << report.vertices
              << " vertices, r grown by " << report.grown_radius << " m, support gap in [" << low
              << ", " << high << "] m (max_error " << max_error << "), " << report.rounds
              << " rounds, " << seconds << " s\n";
  }
}

TEST(StpBvSimplify, MaxErrorWinsOverAnUnreachableVertexCount) {
  const auto points = ellipsoid(800, 5);
  cg::StpBvSimplifyReport report;
  cg::simplifyStpBv(points, {0.005, 1.0, true}, {0.0005, 10}, &report);
  EXPECT_GT(report.vertices, 10);
  EXPECT_FALSE(report.max_vertices_met);
  EXPECT_THROW(cg::simplifyStpBv(points, {0.005, 1.0, true}, {0.0, 0}), cg::GeometryError);
}
