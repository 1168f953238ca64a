// Obstacle shapes: validation, support functions, bounding spheres.

#include <gtest/gtest.h>

#include <limits>

#include "clearance/geometry/error.hpp"
#include "distance_test_helpers.hpp"

namespace clearance::geometry {
namespace {

using Eigen::Vector3d;

TEST(Shapes, RejectInvalidSizesNamingTheValue) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_THROW(Sphere{0.0}, GeometryError);
  EXPECT_THROW(Sphere{-1.0}, GeometryError);
  EXPECT_THROW(Sphere{nan}, GeometryError);
  EXPECT_THROW((Capsule{0.1, inf}), GeometryError);
  EXPECT_THROW((Capsule{-0.1, 1.0}), GeometryError);
  EXPECT_THROW((Box{1.0, 0.0, 1.0}), GeometryError);
  EXPECT_THROW(ConvexPolytope(std::vector<Vector3d>{}, {}), GeometryError);
  EXPECT_THROW(ConvexPolytope({Vector3d(nan, 0, 0)}, {}), GeometryError);
  EXPECT_THROW(
      ConvexPolytope({Vector3d::Zero(), Vector3d::UnitX(), Vector3d::UnitY()}, {{0, 1, 5}}),
      GeometryError);
  EXPECT_THROW(ConvexPolytope({Vector3d::Zero()}, {}, -0.1), GeometryError);
  try {
    Box(1.0, -2.5, 1.0);
    FAIL() << "expected a GeometryError";
  } catch (const GeometryError& e) {
    EXPECT_NE(std::string(e.what()).find("size y"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("-2.5"), std::string::npos) << e.what();
  }
}

TEST(Shapes, PrimitiveSupports) {
  SupportHint hint;
  const Sphere sphere(0.3);
  EXPECT_EQ(sphere.coreSupport(Vector3d::UnitX(), hint), Vector3d::Zero());
  EXPECT_DOUBLE_EQ(sphere.support(Vector3d::UnitY(), hint).y(), 0.3);
  const Capsule capsule(0.1, 0.4);
  EXPECT_EQ(capsule.coreSupport(Vector3d(0.1, 0, 0.9).normalized(), hint), Vector3d(0, 0, 0.2));
  EXPECT_EQ(capsule.coreSupport(Vector3d(0.1, 0, -0.9).normalized(), hint), Vector3d(0, 0, -0.2));
  const Box box(1.0, 2.0, 3.0);
  EXPECT_EQ(box.coreSupport(Vector3d(1, -1, 1).normalized(), hint), Vector3d(0.5, -1.0, 1.5));
  EXPECT_DOUBLE_EQ(box.boundingSphere().radius, Vector3d(0.5, 1.0, 1.5).norm());
}

TEST(Shapes, PolytopeClimbMatchesScanWithAndWithoutHints) {
  std::mt19937_64 rng(7);
  const auto points = test::ellipsoidPoints(rng, 300, Vector3d(0.1, 0.05, 0.2));
  const ConvexPolytope polytope = ConvexPolytope::fromPoints(points);
  ASSERT_GT(polytope.vertices().size(), 100u);
  std::normal_distribution<double> normal(0.0, 1.0);
  SupportHint warm;
  Vector3d direction = Vector3d::UnitX();
  for (int i = 0; i < 5000; ++i) {
    // Alternate smooth drifts (warm hint useful) and jumps (hint far away).
    const Vector3d step(normal(rng), normal(rng), normal(rng));
    direction = (i % 50 == 0) ? step.normalized() : (direction + 0.05 * step).normalized();
    double best = -1e300;
    for (const auto& v : polytope.vertices())
      best = std::max(best, v.dot(direction));
    SupportHint cold;
    EXPECT_NEAR(polytope.coreSupport(direction, cold).dot(direction), best, 1e-15);
    EXPECT_NEAR(polytope.coreSupport(direction, warm).dot(direction), best, 1e-15);
  }
}

TEST(Shapes, PolytopeFromTrianglesDropsUnusedPointsAndBounds) {
  // A unit cube's corners plus an interior point that no triangle uses.
  std::vector<Vector3d> points;
  for (int i = 0; i < 8; ++i)
    points.emplace_back(i & 1, (i >> 1) & 1, (i >> 2) & 1);
  points.emplace_back(0.5, 0.5, 0.5);
  const ConvexHull hull = computeConvexHull(points);
  const ConvexPolytope polytope(
      points,
      [&] {
        // Re-index the hull's triangles into `points`.
        std::vector<std::array<int, 3>> triangles;
        for (const auto& t : hull.triangles) {
          std::array<int, 3> mapped{};
          for (int k = 0; k < 3; ++k)
            for (int i = 0; i < 8; ++i)
              if (points[i] == hull.vertices[t[k]]) mapped[k] = i;
          triangles.push_back(mapped);
        }
        return triangles;
      }(),
      0.01);
  EXPECT_EQ(polytope.vertices().size(), 8u);
  for (int i = 0; i < 8; ++i)
    EXPECT_GE(polytope.neighbourCount(i), 3);
  const BoundingSphere sphere = polytope.boundingSphere();
  for (const auto& v : polytope.vertices())
    EXPECT_LE((v - sphere.center).norm() + polytope.margin(), sphere.radius + 1e-12);
  EXPECT_DOUBLE_EQ(polytope.margin(), 0.01);
}

}  // namespace
}  // namespace clearance::geometry
