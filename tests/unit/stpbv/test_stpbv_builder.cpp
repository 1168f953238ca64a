// The STP-BV builder and support on synthetic shapes, checked against properties of the ball
// hull rather than against our own output:
//  - bounds: h_hull + r <= h_stpbv <= h_hull + r + largest sagitta (METHOD.md §1);
//  - definition: the core support x in direction v is on a rho-ball (centre x - rho v) holding
//    every point, so h_stpbv is never above the true ball hull's support;
//  - it is a support function: v·s(v) >= v·s(u) for all u;
//  - the walk from any hint gives the brute-force answer;
//  - counts known from the geometry (box: 8 vertices, 6 merged faces, 12 tori...).

#include <gtest/gtest.h>

#include <iostream>
#include <random>

#include "clearance/geometry/convex_hull.hpp"
#include "clearance/geometry/error.hpp"
#include "clearance/geometry/stpbv_builder.hpp"
#include "support_checks.hpp"

namespace cg = clearance::geometry;
namespace ct = clearance::testing;

namespace {

/// Slack of the geometric checks (m): rounding of the patch formulas on bodies of 0.1-1 m.
constexpr double kCheckTolerance = 1e-9;

std::vector<Eigen::Vector3d> randomCloud(int count, double radius, unsigned seed) {
  std::mt19937 engine(seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  std::vector<Eigen::Vector3d> points;
  for (int i = 0; i < count; ++i) {
    const Eigen::Vector3d d(normal(engine), normal(engine), normal(engine));
    points.push_back(Eigen::Vector3d(0.3, -0.1, 0.2) +
                     radius * std::cbrt(uniform(engine)) * d.normalized());
  }
  return points;
}

std::vector<Eigen::Vector3d> box(const Eigen::Vector3d& size, int grid) {
  std::vector<Eigen::Vector3d> points;
  for (int i = 0; i <= grid; ++i)
    for (int j = 0; j <= grid; ++j)
      for (int k = 0; k <= grid; ++k) {
        const Eigen::Vector3d t(double(i) / grid - 0.5, double(j) / grid - 0.5,
                                double(k) / grid - 0.5);
        points.push_back(t.cwiseProduct(size));
      }
  return points;
}

std::vector<Eigen::Vector3d> cylinder(double radius, double height, int sides) {
  std::vector<Eigen::Vector3d> points;
  for (int k = 0; k < sides; ++k) {
    const double a = 2.0 * M_PI * k / sides;
    for (double z : {-height / 2, height / 2})
      points.emplace_back(radius * std::cos(a), radius * std::sin(a), z);
  }
  points.emplace_back(0.0, 0.0, 0.0);  // interior point: never a vertex
  return points;
}

/// Runs every property check on the STP-BV of `points`.
void checkStpBv(const std::vector<Eigen::Vector3d>& points, const cg::StpBv& stpbv,
                int directions) {
  const double r = stpbv.smallRadius();
  const double rho = stpbv.bigRadius() - r;
  const double sagitta = stpbv.largestSagitta();
  const auto dirs = ct::fibonacciDirections(directions);
  cg::SupportHint hint;
  std::mt19937 engine(7);
  std::uniform_int_distribution<int> any_patch(-1, stpbv.patchCount() - 1);
  double worst_walk = 0.0;
  for (const auto& v : dirs) {
    const Eigen::Vector3d s = stpbv.support(v, hint);
    const double h = s.dot(v);
    const double h_hull = ct::pointSupport(points, v);
    ASSERT_GE(h, h_hull + r - kCheckTolerance)
        << "below the hull grown by r, v = " << v.transpose();
    ASSERT_LE(h, h_hull + r + sagitta + kCheckTolerance)
        << "beyond the sagitta bound, v = " << v.transpose();
    // Definition of the ball hull's support: the ball of radius rho behind the core support
    // point holds every point.
    const Eigen::Vector3d core = s - r * v;
    const Eigen::Vector3d center = core - rho * v;
    for (const auto& p : points)
      ASSERT_LE((p - center).norm(), rho + kCheckTolerance)
          << "supporting ball misses a point, v = " << v.transpose();
    // Walk (coherent hint, random hint, no hint) against brute force.
    const Eigen::Vector3d brute = stpbv.coreSupportBruteForce(v);
    worst_walk = std::max(worst_walk, (core - brute).norm());
    cg::SupportHint random_hint{any_patch(engine)};
    worst_walk = std::max(worst_walk, (stpbv.coreSupport(v, random_hint) - brute).norm());
    cg::SupportHint cold;
    worst_walk = std::max(worst_walk, (stpbv.coreSupport(v, cold) - brute).norm());
  }
  EXPECT_LE(worst_walk, 1e-12) << "walk and brute force disagree";
  // A support function: s(v) maximises v·x over the other support points.
  const auto few = ct::fibonacciDirections(400);
  std::vector<Eigen::Vector3d> supports;
  for (const auto& u : few)
    supports.push_back(stpbv.coreSupportBruteForce(u));
  for (std::size_t i = 0; i < few.size(); ++i)
    for (std::size_t j = 0; j < few.size(); ++j)
      ASSERT_GE(few[i].dot(supports[i]), few[i].dot(supports[j]) - kCheckTolerance);
}

}  // namespace

TEST(StpBvBuilder, RandomCloudsSatisfyTheBallHullProperties) {
  for (unsigned seed = 1; seed <= 6; ++seed) {
    SCOPED_TRACE(seed);
    const auto points = randomCloud(60, 0.08, seed);
    for (double R : {1.0, 0.25}) {
      cg::StpBvBuildReport report;
      const cg::StpBv stpbv = cg::buildStpBv(points, {0.005, R, false}, &report);
      EXPECT_EQ(report.small_spheres + report.dropped_vertices, report.hull_vertices);
      // Euler: V - E + F = 2 over the written triangles and tori (real + degenerate).
      EXPECT_EQ(
          report.small_spheres - (report.real_tori + report.degenerate_tori) + report.big_spheres,
          2);
      checkStpBv(points, stpbv, 10000);
    }
  }
}

TEST(StpBvBuilder, BoxSidesAreMergedFaces) {
  const auto points = box({0.2, 0.1, 0.05}, 3);
  cg::StpBvBuildReport report;
  const cg::StpBv stpbv = cg::buildStpBv(points, {0.005, 1.0, true}, &report);
  EXPECT_EQ(stpbv.smallSphereCount(), 8);
  EXPECT_EQ(report.faces, 6);
  EXPECT_EQ(report.merged_faces, 6);
  EXPECT_EQ(stpbv.mergedBigSphereCount(), 6);
  EXPECT_EQ(stpbv.bigSphereCount(), 12);  // each side written as two triangles
  EXPECT_EQ(stpbv.realTorusCount(), 12);
  EXPECT_EQ(stpbv.degenerateTorusCount(), 6);
  checkStpBv(points, stpbv, 10000);
}

TEST(StpBvBuilder, CylinderCapsAndSidesAreMergedFaces) {
  const int sides = 24;
  const auto points = cylinder(0.05, 0.2, sides);
  cg::StpBvBuildReport report;
  const cg::StpBv stpbv = cg::buildStpBv(points, {0.005, 1.0, true}, &report);
  EXPECT_EQ(stpbv.smallSphereCount(), 2 * sides);
  EXPECT_EQ(report.faces, sides + 2);
  EXPECT_EQ(stpbv.mergedBigSphereCount(), sides + 2);
  EXPECT_EQ(stpbv.realTorusCount(), 3 * sides);
  checkStpBv(points, stpbv, 10000);
}

/// A cylinder tessellated as an STL exporter writes it: axis along z through `centre`, `sides`
/// segments, each coordinate rounded to float32 when `float32`; one ring after the other
/// (`ring_by_ring`) or the two rings interleaved. (The gift-wrapping meets its ties in an order
/// that depends on the points' order: the float32 failures showed ring by ring.)
std::vector<Eigen::Vector3d> tessellatedCylinder(double radius, double length,
                                                 const Eigen::Vector3d& centre, int sides,
                                                 bool float32, bool ring_by_ring = true) {
  std::vector<Eigen::Vector3d> points;
  for (int i = 0; i < 2 * sides; ++i) {
    const int k = ring_by_ring ? i % sides : i / 2;
    const double z = (ring_by_ring ? i / sides : i % 2) == 0 ? -length / 2 : length / 2;
    const double a = 2.0 * M_PI * k / sides;
    {
      // Each product and sum rounded on its own, as a mesh exporter (or Python) computes them:
      // a fused multiply-add gives other doubles, which can round to other floats.
      volatile double offset[3] = {radius * std::cos(a), radius * std::sin(a), z};
      Eigen::Vector3d p(centre.x() + offset[0], centre.y() + offset[1], centre.z() + offset[2]);
      if (float32)
        for (int c = 0; c < 3; ++c) {
          // Through memory, as an STL file holds it: GCC 12 -O3 folded a plain
          // double(float(x)) away for x and y here.
          const volatile float stored = static_cast<float>(p[c]);
          p[c] = stored;
        }
      points.push_back(p);
    }
  }
  return points;
}

// The reproducer of issue 8: a 4 cm x 5 cm cylinder off the origin, 64, 256 or 720 segments,
// rounded to float32. Its rings are a few 1e-8 m off one sphere: the tolerance ladder could
// not close the faces ("a ball-hull face has fewer than 3 corners", "two ball-hull faces claim
// edge"). It builds, contains every point, keeps the ball-hull bounds with the grown r, and its
// support is within 1e-5 m of the double-precision cylinder's STP-BV in 4000 directions.
TEST(StpBvBuilder, Float32CylinderTessellationsBuild) {
  const Eigen::Vector3d centre(0.1, -0.02, 0.3);
  for (int sides : {64, 256, 720, -64, -720}) {  // < 0: the rings interleaved
    SCOPED_TRACE("sides " + std::to_string(sides));
    const bool ring_by_ring = sides > 0;
    sides = std::abs(sides);
    const auto rounded = tessellatedCylinder(0.04, 0.05, centre, sides, true, ring_by_ring);
    const auto exact = tessellatedCylinder(0.04, 0.05, centre, sides, false);
    cg::StpBvBuildReport report, exact_report;
    const cg::StpBv stpbv = cg::buildStpBv(rounded, {0.005, 1.0, true}, &report);
    const cg::StpBv reference = cg::buildStpBv(exact, {0.005, 1.0, true}, &exact_report);
    std::cout << "[ cylinder ] " << sides << " sides: perturbation " << report.perturbation
              << " m, " << report.faces << " faces (double precision: " << exact_report.faces
              << "); " << report.note << "\n";
    EXPECT_LE(report.perturbation, 1e-5 * 0.33);
    double worst = 0.0;
    cg::SupportHint hint, reference_hint;
    for (const auto& v : ct::fibonacciDirections(4000)) {
      const double h = stpbv.support(v, hint).dot(v);
      worst = std::max(worst, std::abs(h - reference.support(v, reference_hint).dot(v)));
      // Every input point inside; h >= h_hull + r of the rounded points.
      ASSERT_GE(h, ct::pointSupport(rounded, v) + 0.005 - kCheckTolerance) << v.transpose();
    }
    EXPECT_LE(worst, 1e-5);
    std::cout << "[ cylinder ] " << sides << " sides: largest support difference to the "
              << "double-precision STP-BV " << worst << " m\n";
  }
}

TEST(StpBvBuilder, HullVertexInsideTheBallHullOfTheOthersIsDropped) {
  // A flat tetrahedron-like body; a point raised 0.1 mm above the middle of the big face is a
  // convex-hull vertex but below that face's sphere (sagitta about 1.5 mm at R = 1).
  std::vector<Eigen::Vector3d> points{
      {0.1, 0, 0}, {-0.05, 0.0866, 0}, {-0.05, -0.0866, 0}, {0, 0, -0.05}};
  points.emplace_back(0.0, 0.0, 1e-4);
  cg::StpBvBuildReport report;
  const cg::StpBv stpbv = cg::buildStpBv(points, {0.005, 1.0, false}, &report);
  EXPECT_EQ(report.hull_vertices, 5);
  EXPECT_EQ(report.dropped_vertices, 1);
  EXPECT_EQ(stpbv.smallSphereCount(), 4);
  checkStpBv(points, stpbv, 4000);
}

TEST(StpBvBuilder, DegenerateInputsGiveValidVolumes) {
  const Eigen::Vector3d p(0.1, 0.2, 0.3);
  {  // one point (repeated): a sphere of radius r
    const cg::StpBv stpbv = cg::buildStpBv({p, p, p}, {0.01, 1.0, true});
    EXPECT_EQ(stpbv.smallSphereCount(), 1);
    cg::SupportHint hint;
    for (const auto& v : ct::fibonacciDirections(200))
      EXPECT_LE((stpbv.support(v, hint) - (p + 0.01 * v)).norm(), 1e-15);
  }
  {  // two points, and collinear points: a spindle
    const Eigen::Vector3d q = p + Eigen::Vector3d(0.1, -0.05, 0.02);
    const std::vector<Eigen::Vector3d> line{p, q, 0.5 * (p + q), 0.25 * p + 0.75 * q};
    cg::StpBvBuildReport report;
    const cg::StpBv stpbv = cg::buildStpBv(line, {0.005, 1.0, true}, &report);
    EXPECT_EQ(stpbv.smallSphereCount(), 2);
    EXPECT_EQ(stpbv.bigSphereCount(), 0);
    EXPECT_GT(stpbv.largestSagitta(), 0.0);
    checkStpBv(line, stpbv, 4000);
  }
  {  // coplanar: a square (co-circular corners) and a random polygon with inner points
    const std::vector<Eigen::Vector3d> square{
        {0, 0, 0}, {0.1, 0, 0}, {0.1, 0.1, 0}, {0, 0.1, 0}, {0.05, 0.05, 0}};
    cg::StpBvBuildReport report;
    const cg::StpBv stpbv = cg::buildStpBv(square, {0.005, 1.0, true}, &report);
    EXPECT_EQ(stpbv.smallSphereCount(), 4);
    EXPECT_EQ(report.faces, 2);  // one sphere on each side
    EXPECT_EQ(stpbv.realTorusCount(), 4);
    checkStpBv(square, stpbv, 4000);
    std::vector<Eigen::Vector3d> flat = randomCloud(40, 0.1, 3);
    for (auto& x : flat)
      x.z() = 0.02;
    checkStpBv(flat, cg::buildStpBv(flat, {0.005, 1.0, true}), 4000);
  }
}

TEST(StpBvBuilder, BodyTooLargeForRGetsALargerR) {
  const auto points = randomCloud(40, 0.6, 11);
  cg::StpBvBuildReport report;
  const cg::StpBv stpbv = cg::buildStpBv(points, {0.005, 0.5, true}, &report);
  EXPECT_TRUE(report.R_enlarged);
  EXPECT_DOUBLE_EQ(report.R_used, 0.005 + cg::kEnlargedRhoFactor * report.enclosing_radius);
  EXPECT_DOUBLE_EQ(stpbv.bigRadius(), report.R_used);
  EXPECT_FALSE(report.note.empty());
  checkStpBv(points, stpbv, 4000);
  EXPECT_THROW(cg::buildStpBv(points, {0.005, 0.5, false}), cg::GeometryError);
}

TEST(StpBvBuilder, RejectsInvalidInput) {
  const std::vector<Eigen::Vector3d> ok{{0, 0, 0}, {0.1, 0, 0}, {0, 0.1, 0}, {0, 0, 0.1}};
  EXPECT_THROW(cg::buildStpBv({}, {}), cg::GeometryError);
  EXPECT_THROW(cg::buildStpBv(ok, {0.0, 1.0, true}), cg::GeometryError);
  EXPECT_THROW(cg::buildStpBv(ok, {0.01, 0.01, true}), cg::GeometryError);
  EXPECT_THROW(cg::buildStpBv(ok, {0.01, std::nan(""), true}), cg::GeometryError);
  std::vector<Eigen::Vector3d> bad = ok;
  bad[2].y() = std::numeric_limits<double>::infinity();
  EXPECT_THROW(cg::buildStpBv(bad, {}), cg::GeometryError);
}

TEST(StpBvBuilder, BoundingSphereContainsTheVolume) {
  const auto points = randomCloud(50, 0.1, 5);
  const cg::StpBv stpbv = cg::buildStpBv(points, {0.005, 1.0, true});
  const cg::BoundingSphere sphere = stpbv.boundingSphere();
  cg::SupportHint hint;
  double farthest = 0.0;
  for (const auto& v : ct::fibonacciDirections(5000)) {
    const Eigen::Vector3d s = stpbv.support(v, hint);
    EXPECT_LE((s - sphere.center).norm(), sphere.radius + kCheckTolerance);
    farthest = std::max(farthest, (s - sphere.center).norm());
  }
  EXPECT_LE(sphere.radius, farthest + 0.01);  // and not grossly larger
}
