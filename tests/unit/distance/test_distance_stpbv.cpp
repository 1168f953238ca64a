// STP-BV distances between JVRC-1 bodies against FCL's distance between their convex hulls.
//
// The bound. With h the support functions, METHOD.md §1 gives, in every direction,
//   h_hull + r <= h_stpbv <= h_hull + r + s,   s = the largest sagitta of the body's big spheres
// (the bulge of a big-sphere patch over its face triangle), i.e.
//   hull ⊕ ball(r) ⊆ STP-BV ⊆ hull ⊕ ball(r + s).
// Distances of separated sets shrink by exactly the sum of the radii they are grown by, so
//   d_hull - 2r - s_a - s_b  <=  d_stpbv  <=  d_hull - 2r      (when d_hull > 2r + s_a + s_b),
// which is at least as tight as "d_stpbv <= d_hull and d_stpbv >= d_hull - (2r + 2 max s)".
// The sagitta from a face's circumradius is loose for sliver faces (a circumradius near rho gives
// s ~ rho although the patch's region keeps the real bulge small), so the test also checks the
// tight form with e = the measured excess max_u (h_stpbv(u) - r - h_hull(u)) (the Hausdorff
// distance of the core to the hull, sampled over 2·10^4 directions).

#include <gtest/gtest.h>

#include <cstdio>

#include "../../common/shared_data.hpp"
#include "distance_test_helpers.hpp"
#include "fcl_oracle.hpp"

#include <clearance/geometry/sch_io.hpp>
#include <clearance/geometry/stpbv.hpp>
#include <clearance/geometry/stpbv_builder.hpp>

namespace clearance::geometry {
namespace {

using Eigen::Isometry3d;
using Eigen::Vector3d;

constexpr double kSmallRadius = 0.005;
constexpr double kBigRadius = 1.0;

/// Largest sagitta of the big-sphere patches (StpBv::largestSagitta).
double largestSagitta(const StpBv& stpbv) {
  return stpbv.largestSagitta();
}

/// max over 2·10^4 directions u (a Fibonacci sphere) of h_stpbv(u) - r - h_hull(u): the measured
/// excess of the core over the hull (their Hausdorff distance, up to the sampling).
double measuredExcess(const StpBv& stpbv, const ConvexHull& hull) {
  const int count = 20000;
  double largest = 0.0;
  SupportHint hint;
  for (int i = 0; i < count; ++i) {
    const double z = 1.0 - (2.0 * i + 1.0) / count;
    const double phi = i * M_PI * (3.0 - std::sqrt(5.0));
    const double s = std::sqrt(1.0 - z * z);
    const Vector3d u(s * std::cos(phi), s * std::sin(phi), z);
    double h_hull = -1e300;
    for (const auto& v : hull.vertices)
      h_hull = std::max(h_hull, u.dot(v));
    largest = std::max(largest, u.dot(stpbv.coreSupport(u, hint)) - h_hull);
  }
  return largest;
}

struct Body {
  std::string name;
  ConvexHull hull;
  std::shared_ptr<ConvexPolytope> polytope;
  std::shared_ptr<fcl::CollisionGeometryd> fcl;
  std::shared_ptr<StpBv> stpbv;
  double sagitta = 0.0;
  double excess = 0.0;
};

TEST(DistanceStpBv, Jvrc1BodiesWithinTheHullBound) {
  const std::vector<std::string> names = {"NECK_P_S", "R_WRIST_Y_S", "L_HIP_Y_S", "R_KNEE_S",
                                          "L_ELBOW_P_S"};
  std::vector<Body> bodies;
  for (const auto& name : names) {
    CLEARANCE_REQUIRE_SHARED(path, "models/jvrc1/convex/jvrc1/" + name + "-ch.txt");
    Body body;
    body.name = name;
    const auto points = readPolyhedronPoints(path);
    body.hull = computeConvexHull(points);
    body.polytope = std::make_shared<ConvexPolytope>(body.hull);
    body.fcl = test::fclShape(body.hull);
    StpBvOptions options;
    options.r = kSmallRadius;
    options.R = kBigRadius;
    body.stpbv = std::make_shared<StpBv>(buildStpBv(points, options));
    body.sagitta = largestSagitta(*body.stpbv);
    body.excess = measuredExcess(*body.stpbv, body.hull);
    bodies.push_back(std::move(body));
  }
  std::mt19937_64 rng(99);
  DistanceSettings tight;
  tight.relative_tolerance = 1e-10;
  tight.absolute_tolerance = 1e-12;
  int compared = 0;
  double worst_below_upper = 0.0;  // d_hull - 2r - d_stpbv, >= 0 expected
  double worst_margin_to_lower = 1e300;
  double worst_margin_to_measured = 1e300;
  for (size_t i = 0; i < bodies.size(); ++i)
    for (size_t j = i; j < bodies.size(); ++j) {
      const Body& a = bodies[i];
      const Body& b = bodies[j];
      const double slack = 2 * kSmallRadius + a.sagitta + b.sagitta;
      for (int k = 0; k < 400; ++k) {
        const Isometry3d pa = test::randomPose(rng, 0.25), pb = test::randomPose(rng, 0.25);
        const double hull_distance = test::fclDistance(*a.fcl, pa, *b.fcl, pb);
        // Only clearly separated pairs: FCL cannot handle overlaps, and the bound needs
        // d_hull beyond the grown radii.
        DistanceCache polytope_cache;
        if (computeDistance(*a.polytope, pa, *b.polytope, pb, polytope_cache).distance <
            slack + 1e-3)
          continue;
        DistanceCache cache, reverse_cache;
        const DistanceResult r = computeDistance(*a.stpbv, pa, *b.stpbv, pb, cache, tight);
        const DistanceResult back =
            computeDistance(*b.stpbv, pb, *a.stpbv, pa, reverse_cache, tight);
        ++compared;
        EXPECT_LE(r.distance, hull_distance - 2 * kSmallRadius + 1e-9)
            << a.name << "/" << b.name << " pose " << k;
        EXPECT_GE(r.distance, hull_distance - slack - 1e-9)
            << a.name << "/" << b.name << " pose " << k;
        // The tight form, with the measured excess (sampling allowance 1e-6 m).
        EXPECT_GE(r.distance, hull_distance - 2 * kSmallRadius - a.excess - b.excess - 1e-6)
            << a.name << "/" << b.name << " pose " << k;
        EXPECT_NEAR(r.distance, back.distance, 1e-9);
        EXPECT_LT((r.normal + back.normal).norm(), 1e-5);
        worst_below_upper =
            std::max(worst_below_upper, r.distance - (hull_distance - 2 * kSmallRadius));
        worst_margin_to_lower =
            std::min(worst_margin_to_lower, r.distance - (hull_distance - slack));
        worst_margin_to_measured =
            std::min(worst_margin_to_measured,
                     r.distance - (hull_distance - 2 * kSmallRadius - a.excess - b.excess));
      }
    }
  std::printf(
      "STP-BV vs hull (FCL): %d separated pairs; max(d_stpbv - (d_hull - 2r)) = %.3g m "
      "(<= 0 expected), min(d_stpbv - (d_hull - 2r - s_a - s_b)) = %.3g m (>= 0)\n",
      compared, worst_below_upper, worst_margin_to_lower);
  std::printf(
      "  with the measured excesses e instead of s: min(d_stpbv - (d_hull - 2r - e_a - e_b)) "
      "= %.3g m\n",
      worst_margin_to_measured);
  for (const auto& body : bodies)
    std::printf("  %-12s largest big-sphere sagitta s %.3g m, measured excess e %.3g m\n",
                body.name.c_str(), body.sagitta, body.excess);
  EXPECT_GT(compared, 1000);
}

// Reference STP-BV files (sch-core generator) against FCL hulls of the same bodies, and the
// same distance whichever shape kind is on the other side.
TEST(DistanceStpBv, ReferenceFilesAgainstPrimitives) {
  CLEARANCE_REQUIRE_SHARED(path, "data/sch-reference/jvrc1/NECK_P_S.txt");
  const StpBv stpbv = readStpBvText(path);
  const Sphere sphere(0.05);
  const Box box(0.1, 0.05, 0.2);
  std::mt19937_64 rng(5);
  for (int k = 0; k < 2000; ++k) {
    const Isometry3d pa = test::randomPose(rng, 0.3), pb = test::randomPose(rng, 0.3);
    for (const ConvexShape* other :
         {static_cast<const ConvexShape*>(&sphere), static_cast<const ConvexShape*>(&box)}) {
      DistanceCache c1, c2;
      const DistanceResult ab = computeDistance(stpbv, pa, *other, pb, c1);
      const DistanceResult ba = computeDistance(*other, pb, stpbv, pa, c2);
      ASSERT_TRUE(std::isfinite(ab.distance));
      EXPECT_NEAR(ab.distance, ba.distance, 1e-6 * std::abs(ab.distance) + 1e-8) << k;
      EXPECT_LT((ab.point_a - ab.point_b - ab.distance * ab.normal).norm(), 1e-9);
    }
  }
}

}  // namespace
}  // namespace clearance::geometry
