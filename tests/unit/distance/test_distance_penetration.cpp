// Overlapping shapes: penetration depths against closed forms (separating-axis depth of two
// boxes, a sphere inside a box), sign against an independent overlap test.

#include <gtest/gtest.h>

#include "distance_test_helpers.hpp"

namespace clearance::geometry {
namespace {

using Eigen::AngleAxisd;
using Eigen::Isometry3d;
using Eigen::Matrix3d;
using Eigen::Quaterniond;
using Eigen::Vector3d;
using test::makePose;

/// Signed separation of two boxes by the separating-axis theorem over the 15 candidate axes: the
/// largest gap when apart (a lower bound of the distance, > 0 iff apart) and minus the smallest
/// overlap when they intersect, which is exactly the penetration depth (the depth direction is
/// a face normal of the Minkowski difference, and those are among the 15 axes).
double satSeparation(const Vector3d& half_a, const Isometry3d& pa, const Vector3d& half_b,
                     const Isometry3d& pb) {
  const Matrix3d ra = pa.linear(), rb = pb.linear();
  const Vector3d centre = pb.translation() - pa.translation();
  std::vector<Vector3d> axes;
  for (int i = 0; i < 3; ++i)
    axes.push_back(ra.col(i));
  for (int i = 0; i < 3; ++i)
    axes.push_back(rb.col(i));
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      const Vector3d c = ra.col(i).cross(rb.col(j));
      if (c.norm() > 1e-9) axes.push_back(c.normalized());
    }
  double best_gap = -1e300, smallest_overlap = 1e300;
  for (const Vector3d& n : axes) {
    const double ra_extent = (ra.transpose() * n).cwiseAbs().dot(half_a);
    const double rb_extent = (rb.transpose() * n).cwiseAbs().dot(half_b);
    const double gap = std::abs(centre.dot(n)) - ra_extent - rb_extent;
    best_gap = std::max(best_gap, gap);
    smallest_overlap = std::min(smallest_overlap, -gap);
  }
  return best_gap > 0.0 ? best_gap : -smallest_overlap;
}

TEST(DistancePenetration, AxisAlignedBoxesDepth) {
  const Box a(1.0, 1.0, 1.0), b(0.5, 0.5, 0.5);
  DistanceCache cache;
  // Overlap 0.1 along x, 0.3 along y: depth 0.1, normal -x (a moves away from b along -x).
  const DistanceResult r =
      computeDistance(a, makePose(Vector3d::Zero()), b, makePose(Vector3d(0.65, 0.45, 0.0)), cache);
  EXPECT_EQ(r.status, DistanceStatus::DeepPenetration);
  EXPECT_NEAR(r.distance, -0.1, 1e-9);
  EXPECT_LT((r.normal - Vector3d(-1, 0, 0)).norm(), 1e-9);
  EXPECT_LT((r.point_a - r.point_b - r.distance * r.normal).norm(), 1e-9);
  // Identical poses: depth is the smallest half-size sum.
  cache.reset();
  const DistanceResult same =
      computeDistance(a, makePose(Vector3d::Zero()), b, makePose(Vector3d::Zero()), cache);
  EXPECT_NEAR(same.distance, -0.75, 1e-9);
}

TEST(DistancePenetration, RotatedBoxesMatchSeparatingAxisDepth) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> size(0.05, 0.5);
  int overlapping = 0;
  for (int i = 0; i < 3000; ++i) {
    const Vector3d sizes_a(size(rng), size(rng), size(rng)),
        sizes_b(size(rng), size(rng), size(rng));
    const Box a(sizes_a), b(sizes_b);
    const Isometry3d pa = test::randomPose(rng, 0.2), pb = test::randomPose(rng, 0.2);
    DistanceCache cache;
    const DistanceResult r = computeDistance(a, pa, b, pb, cache);
    const double sat = satSeparation(0.5 * sizes_a, pa, 0.5 * sizes_b, pb);
    ASSERT_TRUE(std::isfinite(r.distance));
    if (sat < -1e-9) {
      ++overlapping;
      EXPECT_EQ(r.status, DistanceStatus::DeepPenetration) << i;
      EXPECT_NEAR(r.distance, sat, 1e-7) << i;
    } else if (sat > 1e-9) {
      EXPECT_GT(r.distance, 0.0) << i;
      EXPECT_GE(r.distance, sat - 1e-9) << i;  // SAT gap is a lower bound of the distance
    }
  }
  EXPECT_GT(overlapping, 500);
}

TEST(DistancePenetration, SphereInsideBox) {
  const Box box(0.4, 0.6, 0.8);
  const Sphere sphere(0.05);
  const Quaterniond tilt(AngleAxisd(0.4, Vector3d(1, 1, 1).normalized()));
  const Isometry3d pb = makePose(Vector3d(0.1, 0.2, 0.3), tilt);
  std::mt19937_64 rng(9);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int i = 0; i < 1000; ++i) {
    const Vector3d local(0.19 * u(rng), 0.29 * u(rng), 0.39 * u(rng));
    DistanceCache cache;
    const DistanceResult r = computeDistance(sphere, pb * makePose(local), box, pb, cache);
    // Depth of the centre below the nearest face, plus the radius.
    const double face_depth = (Vector3d(0.2, 0.3, 0.4) - local.cwiseAbs()).minCoeff();
    EXPECT_NEAR(r.distance, -face_depth - 0.05, 1e-9) << i;
    EXPECT_NEAR(test::surfaceDistance(sphere, (pb * makePose(local)).inverse() * r.point_a), 0.0,
                1e-9);
    EXPECT_NEAR(test::surfaceDistance(box, pb.inverse() * r.point_b), 0.0, 1e-9);
  }
}

// Penetration results are symmetric too (EPA from either side).
TEST(DistancePenetration, SymmetricDepth) {
  std::mt19937_64 rng(21);
  const ConvexPolytope a =
      ConvexPolytope::fromPoints(test::ellipsoidPoints(rng, 100, Vector3d(0.1, 0.2, 0.15)));
  const ConvexPolytope b =
      ConvexPolytope::fromPoints(test::ellipsoidPoints(rng, 100, Vector3d(0.15, 0.1, 0.1)));
  int deep = 0;
  for (int i = 0; i < 2000; ++i) {
    const Isometry3d pa = test::randomPose(rng, 0.1), pb = test::randomPose(rng, 0.1);
    DistanceCache c1, c2;
    const DistanceResult ab = computeDistance(a, pa, b, pb, c1);
    const DistanceResult ba = computeDistance(b, pb, a, pa, c2);
    if (ab.status != DistanceStatus::DeepPenetration) continue;
    ++deep;
    EXPECT_NEAR(ab.distance, ba.distance, 1e-6 * std::abs(ab.distance) + 1e-9) << i;
    EXPECT_LT((ab.point_a - ab.point_b - ab.distance * ab.normal).norm(), 1e-9);
  }
  EXPECT_GT(deep, 1000);
}

}  // namespace
}  // namespace clearance::geometry

namespace clearance::geometry {
namespace {

// Exhausted caps still give a finite best estimate, flagged: an upper bound of the distance from
// GJK, a lower bound of the depth from EPA.
TEST(DistancePenetration, CapsReturnFlaggedBestEstimates) {
  std::mt19937_64 rng(8);
  const ConvexPolytope a =
      ConvexPolytope::fromPoints(test::ellipsoidPoints(rng, 200, Eigen::Vector3d(0.1, 0.2, 0.15)));
  const ConvexPolytope b =
      ConvexPolytope::fromPoints(test::ellipsoidPoints(rng, 200, Eigen::Vector3d(0.15, 0.1, 0.1)));
  const Eigen::Isometry3d pa = test::makePose(Eigen::Vector3d::Zero());
  DistanceSettings one_step;
  one_step.max_iterations = 1;
  DistanceCache cache;
  const Eigen::Isometry3d apart = test::makePose(Eigen::Vector3d(0.5, 0.1, 0.05));
  const DistanceResult capped = computeDistance(a, pa, b, apart, cache, one_step);
  cache.reset();
  const DistanceResult exact = computeDistance(a, pa, b, apart, cache);
  EXPECT_EQ(capped.status, DistanceStatus::IterationCap);
  EXPECT_GE(capped.distance, exact.distance - 1e-12);
  EXPECT_LE(capped.iterations, 1);

  DistanceSettings short_epa;
  short_epa.epa_max_iterations = 2;
  const Eigen::Isometry3d deep = test::makePose(Eigen::Vector3d(0.05, 0.02, 0.0));
  cache.reset();
  const DistanceResult rough = computeDistance(a, pa, b, deep, cache, short_epa);
  cache.reset();
  const DistanceResult full = computeDistance(a, pa, b, deep, cache);
  EXPECT_EQ(full.status, DistanceStatus::DeepPenetration);
  EXPECT_EQ(rough.status, DistanceStatus::EpaCapReached);
  EXPECT_TRUE(std::isfinite(rough.distance));
  EXPECT_GE(rough.distance, full.distance - 1e-12);  // depth under-estimated, never over
}

}  // namespace
}  // namespace clearance::geometry
