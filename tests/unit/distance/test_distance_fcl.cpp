// Against FCL (libccd GJK) on separated pairs of polytopes, spheres, boxes and capsules, and on
// separated JVRC-1 hulls.

#include <gtest/gtest.h>

#include <cstdio>

#include "../../common/shared_data.hpp"
#include "distance_test_helpers.hpp"
#include "fcl_oracle.hpp"

namespace clearance::geometry {
namespace {

using Eigen::Isometry3d;
using Eigen::Vector3d;

struct Agreement {
  int compared = 0;
  double worst_error = 0.0;  // m
  void add(double ours, double theirs) {
    ++compared;
    worst_error = std::max(worst_error, std::abs(ours - theirs));
  }
};

/// Random pairs within `range`; the separated ones (by our answer and FCL's) are compared.
Agreement compareSeparated(const ConvexShape& a, const fcl::CollisionGeometryd& fa,
                           const ConvexShape& b, const fcl::CollisionGeometryd& fb, double range,
                           int samples, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  Agreement agreement;
  DistanceSettings tight;
  tight.relative_tolerance = 1e-10;
  tight.absolute_tolerance = 1e-12;
  for (int i = 0; i < samples; ++i) {
    const Isometry3d pa = test::randomPose(rng, range), pb = test::randomPose(rng, range);
    DistanceCache cache;
    const DistanceResult r = computeDistance(a, pa, b, pb, cache, tight);
    if (r.distance < 1e-4 * range) continue;
    const double theirs = test::fclDistance(fa, pa, fb, pb);
    if (theirs <= 0.0) continue;
    agreement.add(r.distance, theirs);
    EXPECT_NEAR(r.distance, theirs, 1e-7) << "sample " << i;
  }
  return agreement;
}

class DistanceFcl : public ::testing::Test {
 protected:
  void SetUp() override {
    std::mt19937_64 rng(31);
    hull_a_ = computeConvexHull(test::ellipsoidPoints(rng, 100, Vector3d(0.1, 0.2, 0.15)));
    hull_b_ = computeConvexHull(test::ellipsoidPoints(rng, 100, Vector3d(0.05, 0.1, 0.2)));
    // A polytope with flat faces and coplanar vertices (a box with extra points on its faces).
    std::vector<Vector3d> faceted;
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    for (int i = 0; i < 60; ++i) {
      Vector3d p(u(rng), u(rng), u(rng));
      p[i % 3] = (i % 2 ? 1.0 : -1.0);
      faceted.push_back(p.cwiseProduct(Vector3d(0.1, 0.05, 0.08)));
    }
    hull_c_ = computeConvexHull(faceted);
  }
  void report(const char* what, const Agreement& agreement) {
    std::printf("%-24s compared %5d  worst |ours - FCL| %.3g m\n", what, agreement.compared,
                agreement.worst_error);
    EXPECT_GT(agreement.compared, 100) << what;
  }
  ConvexHull hull_a_, hull_b_, hull_c_;
};

TEST_F(DistanceFcl, PolytopePairs) {
  const ConvexPolytope a(hull_a_), b(hull_b_), c(hull_c_);
  const auto fa = test::fclShape(hull_a_), fb = test::fclShape(hull_b_),
             fc = test::fclShape(hull_c_);
  report("polytope-polytope", compareSeparated(a, *fa, b, *fb, 0.4, 3000, 1));
  report("polytope-faceted", compareSeparated(a, *fa, c, *fc, 0.4, 3000, 2));
  report("faceted-faceted", compareSeparated(c, *fc, c, *fc, 0.3, 3000, 3));
}

TEST_F(DistanceFcl, PolytopeAndPrimitives) {
  const ConvexPolytope a(hull_a_);
  const auto fa = test::fclShape(hull_a_);
  const Sphere sphere(0.07);
  const Box box(0.1, 0.2, 0.05);
  const Capsule capsule(0.04, 0.2);
  report("polytope-sphere",
         compareSeparated(a, *fa, sphere, *test::fclShape(sphere), 0.4, 3000, 4));
  report("polytope-box", compareSeparated(a, *fa, box, *test::fclShape(box), 0.4, 3000, 5));
  report("polytope-capsule",
         compareSeparated(a, *fa, capsule, *test::fclShape(capsule), 0.4, 3000, 6));
  report("box-capsule", compareSeparated(box, *test::fclShape(box), capsule,
                                         *test::fclShape(capsule), 0.3, 3000, 7));
  report("box-box",
         compareSeparated(box, *test::fclShape(box), box, *test::fclShape(box), 0.3, 3000, 8));
  report("capsule-capsule", compareSeparated(capsule, *test::fclShape(capsule), capsule,
                                             *test::fclShape(capsule), 0.3, 3000, 9));
  report("sphere-box", compareSeparated(sphere, *test::fclShape(sphere), box, *test::fclShape(box),
                                        0.3, 3000, 10));
}

// Separated JVRC-1 body hulls at random relative poses.
TEST_F(DistanceFcl, Jvrc1Hulls) {
  CLEARANCE_REQUIRE_SHARED(head, "models/jvrc1/convex/jvrc1/NECK_P_S-ch.txt");
  CLEARANCE_REQUIRE_SHARED(hand, "models/jvrc1/convex/jvrc1/R_WRIST_Y_S-ch.txt");
  CLEARANCE_REQUIRE_SHARED(thigh, "models/jvrc1/convex/jvrc1/L_HIP_Y_S-ch.txt");
  std::vector<ConvexHull> hulls;
  for (const auto& path : {head, hand, thigh}) {
    std::vector<Vector3d> points;
    std::vector<std::array<int, 3>> triangles;
    ASSERT_TRUE(test::readChFile(path, points, triangles)) << path;
    hulls.push_back(computeConvexHull(points));
  }
  for (size_t i = 0; i < hulls.size(); ++i)
    for (size_t j = i; j < hulls.size(); ++j) {
      const ConvexPolytope a(hulls[i]), b(hulls[j]);
      report("jvrc1 hull pair",
             compareSeparated(a, *test::fclShape(hulls[i]), b, *test::fclShape(hulls[j]), 0.3, 2000,
                              100 + i * 10 + j));
    }
}

}  // namespace
}  // namespace clearance::geometry
