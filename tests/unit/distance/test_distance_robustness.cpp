// 10^5 random pose pairs over every shape kind and three scales (1e-4 m, 1 m, 10 m), including
// touching, deep penetration and identical poses: always an answer within the caps, never NaN,
// the sign agrees with FCL's overlap test away from contact, and FCL's distance on separated ones.

#include <gtest/gtest.h>

#include <cstdio>
#include <limits>
#include <map>

#include "distance_test_helpers.hpp"
#include "fcl_oracle.hpp"

namespace clearance::geometry {
namespace {

using Eigen::Isometry3d;
using Eigen::Vector3d;

struct Entry {
  std::shared_ptr<ConvexShape> shape;
  // FCL geometry at this scale and at scale 1 (null when FCL has no equivalent: rounded). libccd
  // compares squared distances to absolute tolerances, so on sub-millimetre shapes FCL is only
  // accurate to ~1e-6 m; same-scale pairs are therefore compared at scale 1 (scaled geometry and
  // translations), which is exact for a scale-invariant problem.
  std::shared_ptr<fcl::CollisionGeometryd> fcl;
  std::shared_ptr<fcl::CollisionGeometryd> fcl_unit;
  double scale;
  double size;  // bounding radius, m
};

std::vector<Entry> makeShapes(double scale, std::uint64_t seed) {
  std::vector<Entry> shapes;
  auto add = [&](std::shared_ptr<ConvexShape> shape, std::shared_ptr<fcl::CollisionGeometryd> f,
                 std::shared_ptr<fcl::CollisionGeometryd> unit) {
    const double size = shape->boundingSphere().radius;
    shapes.push_back({std::move(shape), std::move(f), std::move(unit), scale, size});
  };
  std::mt19937_64 rng(seed);  // same points at every scale
  const auto unit_points = test::ellipsoidPoints(rng, 100, Vector3d(0.1, 0.2, 0.15));
  const ConvexHull unit_ellipsoid = computeConvexHull(unit_points);
  ConvexHull ellipsoid = unit_ellipsoid;
  for (auto& v : ellipsoid.vertices)
    v *= scale;
  add(std::make_shared<ConvexPolytope>(ellipsoid), test::fclShape(ellipsoid),
      test::fclShape(unit_ellipsoid));
  add(std::make_shared<ConvexPolytope>(ellipsoid, 0.02 * scale), nullptr, nullptr);
  ConvexHull unit_tetra = computeConvexHull(
      {Vector3d(0, 0, 0), Vector3d(0.2, 0, 0), Vector3d(0, 0.2, 0), Vector3d(0, 0, 0.2)});
  ConvexHull tetra = unit_tetra;
  for (auto& v : tetra.vertices)
    v *= scale;
  add(std::make_shared<ConvexPolytope>(tetra), test::fclShape(tetra), test::fclShape(unit_tetra));
  add(std::make_shared<Sphere>(0.1 * scale), test::fclShape(Sphere(0.1 * scale)),
      test::fclShape(Sphere(0.1)));
  add(std::make_shared<Box>(0.2 * scale, 0.1 * scale, 0.3 * scale),
      test::fclShape(Box(0.2 * scale, 0.1 * scale, 0.3 * scale)),
      test::fclShape(Box(0.2, 0.1, 0.3)));
  add(std::make_shared<Box>(0.3 * scale, 0.3 * scale, 0.001 * scale),
      test::fclShape(Box(0.3 * scale, 0.3 * scale, 0.001 * scale)),
      test::fclShape(Box(0.3, 0.3, 0.001)));
  add(std::make_shared<Capsule>(0.05 * scale, 0.3 * scale),
      test::fclShape(Capsule(0.05 * scale, 0.3 * scale)), test::fclShape(Capsule(0.05, 0.3)));
  return shapes;
}

/// Closed-form surface distance for primitives, NaN for polytopes.
double surfaceDistanceAny(const ConvexShape& shape, const Vector3d& p) {
  if (const auto* s = dynamic_cast<const Sphere*>(&shape)) return test::surfaceDistance(*s, p);
  if (const auto* b = dynamic_cast<const Box*>(&shape)) return test::surfaceDistance(*b, p);
  if (const auto* c = dynamic_cast<const Capsule*>(&shape)) return test::surfaceDistance(*c, p);
  return std::numeric_limits<double>::quiet_NaN();
}

Eigen::Isometry3d scaled(Eigen::Isometry3d pose, double factor) {
  pose.translation() *= factor;
  return pose;
}

TEST(DistanceRobustness, HundredThousandRandomPairs) {
  std::mt19937_64 rng(2024);
  std::vector<std::vector<Entry>> scales;
  for (double scale : {1e-3, 1.0, 10.0 / 0.3})
    scales.push_back(makeShapes(scale, 77));
  // Scale 1e-3 makes shapes of 0.1-0.3 mm (1e-4 m), 10/0.3 makes shapes of ~10 m.
  const DistanceSettings settings;
  const int cap = settings.max_iterations + settings.epa_max_iterations + 10;
  std::map<std::string, int> statuses;
  int compared = 0, sign_checked = 0, sign_disagree = 0, touching_checked = 0;
  double worst_relative = 0.0, worst_touching = 0.0;
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const int kSamples = 100000;
  for (int i = 0; i < kSamples; ++i) {
    // Mostly same-scale pairs, one in eight mixes scales (tiny against huge).
    const int scale_a = i % 3;
    const int scale_b = (i % 8 == 0) ? (i / 8) % 3 : scale_a;
    const auto& set_a = scales[scale_a];
    const auto& set_b = scales[scale_b];
    const Entry& a = set_a[(i / 3) % set_a.size()];
    const Entry& b = set_b[(i / 7) % set_b.size()];
    const double range = a.size + b.size;
    const int kind = i % 5;  // 0,1 random, 2 deep, 3 identical, 4 touching
    Isometry3d pa = test::randomPose(rng, range);
    Isometry3d pb = test::randomPose(rng, range);
    if (kind == 2)
      pb.translation() =
          pa.translation() + 0.1 * range * (pb.translation() - pa.translation()) / range;
    if (kind == 3) pb = pa;

    DistanceCache cache;
    DistanceResult r = computeDistance(*a.shape, pa, *b.shape, pb, cache, settings);
    if (kind == 4) {
      // Slide b along the normal by the signed distance: the shapes then touch (exactly for
      // separated and shallow cases; for EPA depths up to its tolerance).
      pb.translation() += r.distance * r.normal;
      cache.reset();
      r = computeDistance(*a.shape, pa, *b.shape, pb, cache, settings);
      ++touching_checked;
      worst_touching = std::max(worst_touching, std::abs(r.distance) / range);
      EXPECT_LT(std::abs(r.distance), 1e-5 * range) << "sample " << i;
    }
    ++statuses[toString(r.status)];
    ASSERT_TRUE(std::isfinite(r.distance) && r.point_a.allFinite() && r.point_b.allFinite() &&
                r.normal.allFinite())
        << "sample " << i;
    ASSERT_NEAR(r.normal.norm(), 1.0, 1e-9) << "sample " << i;
    ASSERT_LE(r.iterations, cap) << "sample " << i;
    ASSERT_NE(r.status, DistanceStatus::InvalidInput);
    EXPECT_LT((r.point_a - r.point_b - r.distance * r.normal).norm(), 1e-6 * range)
        << "sample " << i << " kind " << kind << " shapes " << (i / 3) % set_a.size() << "@"
        << scale_a << ", " << (i / 7) % set_b.size() << "@" << scale_b << " " << toString(r.status)
        << " d " << r.distance;

    // Witness points on the surfaces (primitives have closed-form surface distances).
    const double on_a = surfaceDistanceAny(*a.shape, pa.inverse() * r.point_a);
    const double on_b = surfaceDistanceAny(*b.shape, pb.inverse() * r.point_b);
    if (std::isfinite(on_a)) {
      EXPECT_LT(std::abs(on_a), 1e-6 * range) << "sample " << i;
    }
    if (std::isfinite(on_b)) {
      EXPECT_LT(std::abs(on_b), 1e-6 * range) << "sample " << i;
    }

    if (!a.fcl || !b.fcl) continue;
    const bool same_scale = scale_a == scale_b;
    // Sign against FCL's overlap test, away from contact (FCL's own tolerance is ~1e-6).
    if (std::abs(r.distance) > 1e-4 * range) {
      ++sign_checked;
      const bool fcl_overlap = same_scale ? test::fclCollide(*a.fcl_unit, scaled(pa, 1.0 / a.scale),
                                                             *b.fcl_unit, scaled(pb, 1.0 / a.scale))
                                          : test::fclCollide(*a.fcl, pa, *b.fcl, pb);
      if (fcl_overlap != (r.distance < 0)) {
        ++sign_disagree;
        ADD_FAILURE() << "sample " << i << ": distance " << r.distance << " but FCL overlap "
                      << fcl_overlap;
      }
    }
    if (r.distance > 1e-4 * range) {
      const double theirs =
          same_scale ? a.scale * test::fclDistance(*a.fcl_unit, scaled(pa, 1.0 / a.scale),
                                                   *b.fcl_unit, scaled(pb, 1.0 / a.scale))
                     : test::fclDistance(*a.fcl, pa, *b.fcl, pb);
      ++compared;
      const double relative = std::abs(r.distance - theirs) / range;
      worst_relative = std::max(worst_relative, relative);
      // Both are upper bounds of the true distance (distances of actual point pairs): ours must
      // not exceed FCL's by more than our own tolerance (settings: relative 1e-6, absolute 1e-9),
      // and FCL's libccd is trusted to 5e-6 of the size (it is looser on thin plates).
      EXPECT_LE(r.distance,
                theirs + settings.relative_tolerance * r.distance + settings.absolute_tolerance)
          << "sample " << i;
      EXPECT_LT(relative, 5e-6) << "sample " << i << " kind " << kind << " shapes "
                                << (i / 3) % set_a.size() << "@" << scale_a << ", "
                                << (i / 7) % set_b.size() << "@" << scale_b << ": ours "
                                << r.distance << " FCL " << theirs << " " << toString(r.status);
    }
  }
  std::printf("statuses:");
  for (const auto& [name, count] : statuses)
    std::printf(" %s %d", name.c_str(), count);
  std::printf("\nFCL distance compared on %d separated pairs, worst |ours - FCL| / size %.3g\n",
              compared, worst_relative);
  std::printf("FCL overlap test agreed on %d of %d; touching pairs %d, worst |d| / size %.3g\n",
              sign_checked - sign_disagree, sign_checked, touching_checked, worst_touching);
  EXPECT_GT(compared, 10000);
}

}  // namespace
}  // namespace clearance::geometry
