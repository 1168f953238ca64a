// Convex hulls with qhull: closed, outward-oriented triangles, extreme points only, and the flat
// and degenerate cases.

#include <gtest/gtest.h>

#include <random>

#include "clearance/geometry/convex_hull.hpp"
#include "clearance/geometry/error.hpp"
#include "support_checks.hpp"

namespace cg = clearance::geometry;
namespace ct = clearance::testing;

TEST(ConvexHull, CubeWithInteriorDuplicateAndCoplanarPoints) {
  std::vector<Eigen::Vector3d> points;
  for (int i = 0; i < 8; ++i)
    points.emplace_back(i & 1 ? 0.5 : -0.5, i & 2 ? 0.5 : -0.5, i & 4 ? 0.5 : -0.5);
  points.push_back(points[3]);          // duplicate
  points.emplace_back(0.0, 0.0, 0.0);   // interior
  points.emplace_back(0.5, 0.1, -0.2);  // on a face
  points.emplace_back(0.5, 0.5, 0.0);   // on an edge
  const cg::ConvexHull hull = cg::computeConvexHull(points);
  EXPECT_EQ(hull.vertices.size(), 8u);
  EXPECT_EQ(hull.triangles.size(), 12u);
  EXPECT_NEAR(hull.volume, 1.0, 1e-12);
  EXPECT_NEAR(hull.area, 6.0, 1e-12);
  // Outward: every other vertex is behind each triangle's plane.
  for (const auto& t : hull.triangles) {
    const Eigen::Vector3d& a = hull.vertices[t[0]];
    const Eigen::Vector3d n = (hull.vertices[t[1]] - a).cross(hull.vertices[t[2]] - a);
    for (const auto& v : hull.vertices)
      EXPECT_LE(n.dot(v - a), 1e-12);
  }
}

TEST(ConvexHull, RandomCloudHullHasTheCloudsSupport) {
  std::mt19937 engine(2);
  std::normal_distribution<double> normal(0.0, 1.0);
  std::vector<Eigen::Vector3d> points;
  for (int i = 0; i < 500; ++i)
    points.emplace_back(normal(engine), normal(engine), normal(engine));
  const cg::ConvexHull hull = cg::computeConvexHull(points);
  for (const auto& v : ct::fibonacciDirections(2000))
    EXPECT_DOUBLE_EQ(ct::pointSupport(hull.vertices, v), ct::pointSupport(points, v));
  // Euler for a closed triangulated sphere: F = 2V - 4.
  EXPECT_EQ(hull.triangles.size(), 2 * hull.vertices.size() - 4);
}

TEST(ConvexHull, FlatInputGivesExtremePointsAndZeroVolume) {
  const std::vector<Eigen::Vector3d> square{{0, 0, 1}, {1, 0, 1},     {1, 1, 1},
                                            {0, 1, 1}, {0.5, 0.5, 1}, {0.5, 0, 1}};
  const cg::ConvexHull planar = cg::computeConvexHull(square);
  EXPECT_EQ(planar.vertices.size(), 4u);
  EXPECT_EQ(planar.volume, 0.0);
  EXPECT_NEAR(planar.area, 2.0, 1e-12);  // both sides
  const std::vector<Eigen::Vector3d> line{{0, 0, 0}, {1, 1, 1}, {0.5, 0.5, 0.5}, {2, 2, 2}};
  const cg::ConvexHull segment = cg::computeConvexHull(line);
  ASSERT_EQ(segment.vertices.size(), 2u);
  EXPECT_EQ(segment.volume, 0.0);
  EXPECT_DOUBLE_EQ((segment.vertices[0] - segment.vertices[1]).norm(), std::sqrt(12.0));
  const cg::ConvexHull point = cg::computeConvexHull({{1, 2, 3}, {1, 2, 3}});
  EXPECT_EQ(point.vertices.size(), 1u);
  // One and two points: the SVD has fewer than three singular values.
  const cg::ConvexHull single = cg::computeConvexHull({{1, 2, 3}});
  ASSERT_EQ(single.vertices.size(), 1u);
  EXPECT_EQ(single.vertices[0], Eigen::Vector3d(1, 2, 3));
  const cg::ConvexHull two = cg::computeConvexHull({{0, 0, 0}, {0, 0, 1}});
  EXPECT_EQ(two.vertices.size(), 2u);
  EXPECT_EQ(two.volume, 0.0);
}

TEST(ConvexHull, RejectsEmptyAndNonFiniteInput) {
  EXPECT_THROW(cg::computeConvexHull({}), cg::GeometryError);
  EXPECT_THROW(cg::computeConvexHull({{0, 0, 0}, {1, std::nan(""), 0}}), cg::GeometryError);
}
