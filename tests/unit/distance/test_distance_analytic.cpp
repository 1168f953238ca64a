// Distances with closed-form answers: spheres, boxes, capsules; witness points on the surfaces;
// symmetry; warm start against cold start; continuity through contact.

#include <gtest/gtest.h>

#include "distance_test_helpers.hpp"

namespace clearance::geometry {
namespace {

using Eigen::AngleAxisd;
using Eigen::Isometry3d;
using Eigen::Quaterniond;
using Eigen::Vector3d;
using test::makePose;

DistanceResult query(const ConvexShape& a, const Isometry3d& pa, const ConvexShape& b,
                     const Isometry3d& pb, const DistanceSettings& settings = {}) {
  DistanceCache cache;
  return computeDistance(a, pa, b, pb, cache, settings);
}

void expectConsistent(const DistanceResult& r) {
  EXPECT_TRUE(std::isfinite(r.distance));
  EXPECT_NEAR(r.normal.norm(), 1.0, 1e-12);
  // point_a - point_b = distance * normal, in every case.
  EXPECT_LT((r.point_a - r.point_b - r.distance * r.normal).norm(), 1e-9);
}

TEST(DistanceAnalytic, SphereSphere) {
  const Sphere a(0.2), b(0.3);
  const Isometry3d pa = makePose(Vector3d(0.1, 0.2, 0.3));
  const Vector3d offset = Vector3d(1.0, -2.0, 0.5).normalized();
  for (double centre_distance : {2.0, 0.6, 0.5 + 1e-9, 0.5, 0.4, 0.1, 1e-6}) {
    const Isometry3d pb = makePose(pa.translation() + centre_distance * offset);
    const DistanceResult r = query(a, pa, b, pb);
    expectConsistent(r);
    EXPECT_NEAR(r.distance, centre_distance - 0.5, 1e-12) << centre_distance;
    EXPECT_LT((r.normal + offset).norm(), 1e-9) << centre_distance;  // from b toward a
    EXPECT_NEAR(test::surfaceDistance(a, pa.inverse() * r.point_a), 0.0, 1e-12);
    EXPECT_NEAR(test::surfaceDistance(b, pb.inverse() * r.point_b), 0.0, 1e-12);
    EXPECT_EQ(r.status,
              centre_distance > 0.5 ? DistanceStatus::Separated : DistanceStatus::Overlapping);
  }
  // Coincident centres: any normal, depth r_a + r_b.
  const DistanceResult r = query(a, pa, b, pa);
  expectConsistent(r);
  EXPECT_NEAR(r.distance, -0.5, 1e-12);
}

TEST(DistanceAnalytic, BoxBoxFaceAndCorner) {
  const Box a(1.0, 1.0, 1.0), b(0.4, 0.6, 0.8);
  const Isometry3d pa = makePose(Vector3d::Zero());
  // Face to face along x with a gap of 0.3.
  DistanceResult r = query(a, pa, b, makePose(Vector3d(0.5 + 0.2 + 0.3, 0.1, -0.1)));
  expectConsistent(r);
  EXPECT_NEAR(r.distance, 0.3, 1e-12);
  EXPECT_LT((r.normal - Vector3d(-1, 0, 0)).norm(), 1e-12);
  // b turned 45° about z: its edge (corner in projection) faces a at 0.2*sqrt(2)+0.3*sqrt(2)...
  const Quaterniond turn(AngleAxisd(M_PI / 4, Vector3d::UnitZ()));
  const double reach = (0.2 + 0.3) / std::sqrt(2.0);  // half-diagonal of b's x-y section along x
  r = query(a, pa, b, makePose(Vector3d(0.5 + reach + 0.25, 0.0, 0.0), turn));
  expectConsistent(r);
  EXPECT_NEAR(r.distance, 0.25, 1e-12);
  // Corner to corner along the diagonal of a.
  const Vector3d diagonal = Vector3d(1, 1, 1).normalized();
  const Vector3d corner_b = Vector3d(0.2, 0.3, 0.4);
  const Isometry3d pb = makePose(Vector3d(0.5, 0.5, 0.5) + 0.1 * diagonal + corner_b);
  r = query(a, pa, b, pb);
  expectConsistent(r);
  EXPECT_NEAR(r.distance, 0.1, 1e-10);
  EXPECT_NEAR(test::surfaceDistance(a, r.point_a), 0.0, 1e-10);
  EXPECT_NEAR(test::surfaceDistance(b, pb.inverse() * r.point_b), 0.0, 1e-10);
}

TEST(DistanceAnalytic, CapsuleSphere) {
  const Capsule capsule(0.05, 0.4);  // segment z in [-0.2, 0.2]
  const Sphere sphere(0.1);
  const Quaterniond tilt(AngleAxisd(0.7, Vector3d(1, 2, 0).normalized()));
  const Isometry3d pc = makePose(Vector3d(0.3, -0.1, 0.2), tilt);
  // Beside the segment's middle: distance to the axis minus both radii.
  Isometry3d ps = pc * makePose(Vector3d(0.5, 0.0, 0.1));
  DistanceResult r = query(capsule, pc, sphere, ps);
  expectConsistent(r);
  EXPECT_NEAR(r.distance, 0.5 - 0.15, 1e-12);
  // Beyond the end cap.
  ps = pc * makePose(Vector3d(0.3, 0.0, 0.6));
  r = query(capsule, pc, sphere, ps);
  expectConsistent(r);
  EXPECT_NEAR(r.distance, Vector3d(0.3, 0.0, 0.4).norm() - 0.15, 1e-12);
  EXPECT_NEAR(test::surfaceDistance(capsule, pc.inverse() * r.point_a), 0.0, 1e-12);
  EXPECT_NEAR(test::surfaceDistance(sphere, ps.inverse() * r.point_b), 0.0, 1e-12);
  // Sphere centre on the segment: cores touch, depth = both radii.
  ps = pc * makePose(Vector3d(0.0, 0.0, 0.05));
  r = query(capsule, pc, sphere, ps);
  expectConsistent(r);
  EXPECT_NEAR(r.distance, -0.15, 1e-12);
  EXPECT_NEAR(std::abs(r.normal.dot(pc.linear() * Vector3d::UnitZ())), 0.0, 1e-9);
}

TEST(DistanceAnalytic, CapsuleCapsuleCrossingAndParallel) {
  const Capsule a(0.05, 1.0), b(0.02, 1.0);
  const Isometry3d pa = makePose(Vector3d::Zero());
  // Crossing at right angles, axes 0.3 apart along y.
  DistanceResult r = query(
      a, pa, b,
      makePose(Vector3d(0.0, 0.3, 0.0), Quaterniond(AngleAxisd(M_PI / 2, Vector3d::UnitY()))));
  expectConsistent(r);
  EXPECT_NEAR(r.distance, 0.3 - 0.07, 1e-12);
  // Crossing through each other (segments intersect): depth = both radii, normal ⟂ both axes.
  r = query(a, pa, b,
            makePose(Vector3d::Zero(), Quaterniond(AngleAxisd(M_PI / 2, Vector3d::UnitY()))));
  expectConsistent(r);
  EXPECT_NEAR(r.distance, -0.07, 1e-12);
  EXPECT_NEAR(std::abs(r.normal.y()), 1.0, 1e-9);
  // Parallel, overlapping in z: the closest points are not unique, the distance is.
  r = query(a, pa, b, makePose(Vector3d(0.2, 0.0, 0.3)));
  expectConsistent(r);
  EXPECT_NEAR(r.distance, 0.2 - 0.07, 1e-12);
}

// Witness points lie on the surfaces and the result is symmetric, over random pairs.
template <typename ShapeA, typename ShapeB>
void checkRandomPairs(const ShapeA& a, const ShapeB& b, double range, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  for (int i = 0; i < 2000; ++i) {
    const Isometry3d pa = test::randomPose(rng, range);
    const Isometry3d pb = test::randomPose(rng, range);
    const DistanceResult ab = query(a, pa, b, pb);
    const DistanceResult ba = query(b, pb, a, pa);
    expectConsistent(ab);
    EXPECT_NEAR(ab.distance, ba.distance, 1e-9 + 1e-6 * std::abs(ab.distance));
    if (ab.status == DistanceStatus::Separated) {
      EXPECT_LT((ab.normal + ba.normal).norm(), 1e-4) << i;
    }
    EXPECT_NEAR(test::surfaceDistance(a, pa.inverse() * ab.point_a), 0.0, 1e-8) << i;
    EXPECT_NEAR(test::surfaceDistance(b, pb.inverse() * ab.point_b), 0.0, 1e-8) << i;
  }
}

TEST(DistanceAnalytic, WitnessPointsOnSurfacesAndSymmetry) {
  checkRandomPairs(Box(0.3, 0.2, 0.1), Sphere(0.1), 0.3, 1);
  checkRandomPairs(Capsule(0.05, 0.3), Box(0.2, 0.2, 0.3), 0.3, 2);
  checkRandomPairs(Capsule(0.05, 0.3), Sphere(0.08), 0.3, 3);
  checkRandomPairs(Box(0.1, 0.4, 0.2), Box(0.3, 0.1, 0.1), 0.3, 4);
}

TEST(DistanceAnalytic, PolytopeWitnessPointsOnSurfacesAndSymmetry) {
  std::mt19937_64 rng(11);
  const ConvexHull hull_a =
      computeConvexHull(test::ellipsoidPoints(rng, 100, Vector3d(0.1, 0.2, 0.15)));
  const ConvexHull hull_b =
      computeConvexHull(test::ellipsoidPoints(rng, 100, Vector3d(0.05, 0.1, 0.2)));
  const ConvexPolytope a(hull_a), b(hull_b, 0.01);
  const auto planes_a = test::hullPlanes(hull_a), planes_b = test::hullPlanes(hull_b);
  for (int i = 0; i < 2000; ++i) {
    const Isometry3d pa = test::randomPose(rng, 0.3), pb = test::randomPose(rng, 0.3);
    const DistanceResult ab = query(a, pa, b, pb);
    const DistanceResult ba = query(b, pb, a, pa);
    expectConsistent(ab);
    EXPECT_NEAR(ab.distance, ba.distance, 1e-9 + 1e-6 * std::abs(ab.distance)) << i;
    EXPECT_NEAR(test::planeDistance(planes_a, pa.inverse() * ab.point_a), 0.0, 1e-9) << i;
    // b is rounded: its core witness is point_b - margin * normal (back toward the core).
    const Vector3d core_b = pb.inverse() * (ab.point_b - 0.01 * ab.normal);
    EXPECT_NEAR(test::planeDistance(planes_b, core_b), 0.0, 1e-9) << i;
  }
}

// A trajectory at 200 Hz rates: warm-started answers equal cold ones and need fewer iterations.
TEST(DistanceAnalytic, WarmStartEqualsColdStart) {
  std::mt19937_64 rng(5);
  const ConvexPolytope a =
      ConvexPolytope::fromPoints(test::ellipsoidPoints(rng, 100, Vector3d(0.1, 0.2, 0.15)));
  const ConvexPolytope b =
      ConvexPolytope::fromPoints(test::ellipsoidPoints(rng, 100, Vector3d(0.15, 0.1, 0.1)));
  DistanceCache warm;
  long warm_iterations = 0, cold_iterations = 0;
  const int steps = 2000;
  for (int i = 0; i < steps; ++i) {
    const double t = i * 0.005;
    const Isometry3d pa =
        makePose(Vector3d::Zero(), Quaterniond(AngleAxisd(0.5 * t, Vector3d::UnitZ())));
    const Isometry3d pb = makePose(
        Vector3d(0.35 + 0.2 * std::sin(t), 0.1 * std::cos(1.3 * t), 0.05 * std::sin(0.7 * t)),
        Quaterniond(AngleAxisd(t, Vector3d(1, 1, 0).normalized())));
    const DistanceResult w = computeDistance(a, pa, b, pb, warm);
    const DistanceResult c = query(a, pa, b, pb);
    EXPECT_NEAR(w.distance, c.distance, 1e-7 * std::max(1.0, std::abs(c.distance))) << i;
    warm_iterations += w.iterations;
    cold_iterations += c.iterations;
  }
  EXPECT_LT(warm_iterations, cold_iterations);
  RecordProperty("mean_warm_iterations", std::to_string(double(warm_iterations) / steps));
  std::printf("mean iterations: warm %.2f, cold %.2f\n", double(warm_iterations) / steps,
              double(cold_iterations) / steps);
}

// Through contact, the signed distance is 1-Lipschitz in the translation and the normal turns
// by an amount that shrinks with the step (no jump at distance 0).
template <typename ShapeA, typename ShapeB>
void checkContinuityThroughContact(const ShapeA& a, const ShapeB& b, const Isometry3d& pa,
                                   const Vector3d& start, const Vector3d& end,
                                   const Quaterniond& rotation_b) {
  for (int steps : {200, 2000}) {
    DistanceCache cache;
    DistanceResult previous;
    double largest_turn = 0.0;
    bool crossed_zero = false;
    for (int i = 0; i <= steps; ++i) {
      const Vector3d position = start + (end - start) * (double(i) / steps);
      const DistanceResult r = computeDistance(a, pa, b, makePose(position, rotation_b), cache);
      expectConsistent(r);
      if (i > 0) {
        EXPECT_LE(std::abs(r.distance - previous.distance),
                  (end - start).norm() / steps * (1 + 1e-6) + 1e-9);
        largest_turn =
            std::max(largest_turn, std::acos(std::clamp(r.normal.dot(previous.normal), -1.0, 1.0)));
        crossed_zero = crossed_zero || (r.distance < 0) != (previous.distance < 0);
      }
      previous = r;
    }
    EXPECT_TRUE(crossed_zero);
    // A path of a few cm through contact: the normal may turn, but by O(step) per step.
    EXPECT_LT(largest_turn, 50.0 / steps) << "steps " << steps;
  }
}

TEST(DistanceAnalytic, NormalContinuousThroughContact) {
  const Quaterniond tilt(AngleAxisd(0.3, Vector3d(1, 2, 3).normalized()));
  const Isometry3d pa = makePose(Vector3d::Zero());
  // Box into box, oblique path, margins 0: GJK outside, EPA inside.
  checkContinuityThroughContact(Box(0.2, 0.2, 0.2), Box(0.1, 0.1, 0.1), pa,
                                Vector3d(0.3, 0.02, 0.01), Vector3d(0.1, 0.03, 0.0), tilt);
  // Sphere into box.
  checkContinuityThroughContact(Box(0.2, 0.2, 0.2), Sphere(0.05), pa, Vector3d(0.2, 0.05, 0.03),
                                Vector3d(0.09, 0.04, 0.02), tilt);
  // Capsule into capsule (core + margin: exact through contact).
  checkContinuityThroughContact(Capsule(0.05, 0.3), Capsule(0.03, 0.2), pa,
                                Vector3d(0.2, 0.05, 0.0), Vector3d(0.03, 0.0, 0.01), tilt);
}

TEST(DistanceAnalytic, EarlyExitGivesALowerBound) {
  const Box a(0.2, 0.2, 0.2), b(0.2, 0.2, 0.2);
  DistanceSettings settings;
  settings.early_exit_distance = 0.1;
  const Isometry3d pb =
      makePose(Vector3d(1.0, 0.3, 0.2), Quaterniond(AngleAxisd(0.4, Vector3d::UnitY())));
  const DistanceResult exact = query(a, makePose(Vector3d::Zero()), b, pb);
  const DistanceResult bound = query(a, makePose(Vector3d::Zero()), b, pb, settings);
  EXPECT_EQ(bound.status, DistanceStatus::EarlyExit);
  EXPECT_GT(bound.distance, 0.1);
  EXPECT_LE(bound.distance, exact.distance + 1e-12);
}

TEST(DistanceAnalytic, NonFinitePoseIsReportedNotNan) {
  const Sphere s(0.1);
  Isometry3d bad = makePose(Vector3d::Zero());
  bad.translation().x() = std::numeric_limits<double>::quiet_NaN();
  const DistanceResult r = query(s, bad, s, makePose(Vector3d::UnitX()));
  EXPECT_EQ(r.status, DistanceStatus::InvalidInput);
  EXPECT_TRUE(std::isfinite(r.distance));
}

}  // namespace
}  // namespace clearance::geometry
