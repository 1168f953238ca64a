// Robustness of the distance on STP-BVs (the 10^5 random pose pairs, STP-BV part):
// JVRC-1 bodies at three scales (1 mm, 1 m and 20 m across, radii scaled with them) in random,
// touching, deep and identical poses, warm and cold. Always an answer within the caps and no NaN;
// on the separated poses the hull bound d_hull - 2r - s_a - s_b <= d <= d_hull - 2r against FCL's
// hull distance; the sign agrees with FCL's overlap test of the hulls grown by nothing.

#include <gtest/gtest.h>

#include <map>

#include "distance_test_helpers.hpp"
#include "fcl_oracle.hpp"
#include "shared_data.hpp"

#include <clearance/geometry/sch_io.hpp>
#include <clearance/geometry/stpbv.hpp>
#include <clearance/geometry/stpbv_builder.hpp>

namespace clearance::geometry {
namespace {

struct ScaledBody {
  std::shared_ptr<StpBv> stpbv;
  std::shared_ptr<fcl::CollisionGeometryd> hull;
  double size = 0.0;  ///< bounding radius (m)
  double sagitta = 0.0;
};

TEST(DistanceStpBvRobustness, RandomTouchingDeepAndIdenticalPosesAtThreeScales) {
  const char* names[] = {"NECK_P_S", "R_WRIST_Y_S", "L_KNEE_S"};
  std::vector<ScaledBody> bodies;
  for (const double scale : {1e-3, 1.0, 20.0}) {
    for (const char* name : names) {
      CLEARANCE_REQUIRE_SHARED(path, std::string("models/jvrc1/convex/jvrc1/") + name + "-ch.txt");
      std::vector<Eigen::Vector3d> points = readPolyhedronPoints(path);
      for (auto& p : points)
        p *= scale;
      StpBvOptions options;
      options.r = 0.005 * scale;
      options.R = 1.0 * scale;
      ScaledBody b;
      b.stpbv = std::make_shared<StpBv>(buildStpBv(points, options));
      b.hull = test::fclShape(computeConvexHull(points));
      b.size = b.stpbv->boundingSphere().radius + b.stpbv->boundingSphere().center.norm();
      b.sagitta = b.stpbv->largestSagitta();
      bodies.push_back(b);
    }
  }
  std::mt19937_64 rng(2026);
  std::uniform_int_distribution<size_t> pick(0, bodies.size() - 1);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const DistanceSettings settings;
  const int cap = settings.max_iterations + settings.epa_max_iterations + settings.curvature_steps;
  constexpr int kPairs = 100000;
  std::map<DistanceStatus, int> statuses;
  int separated_checked = 0, sign_checked = 0;
  // Warm caches are per ordered pair (distance.hpp); half the queries use the pair's, half a cold
  // one.
  std::map<std::pair<size_t, size_t>, DistanceCache> warm;
  for (int k = 0; k < kPairs; ++k) {
    const size_t ia = pick(rng), ib = pick(rng);
    const ScaledBody& a = bodies[ia];
    const ScaledBody& b = bodies[ib];
    const double reach = a.size + b.size;
    Eigen::Isometry3d pa = test::randomPose(rng, reach), pb = test::randomPose(rng, reach);
    const int kind = k % 4;
    if (kind == 1) pb = pa;  // identical
    if (kind == 2)
      pb.translation() = pa.translation() + 0.1 * reach * Eigen::Vector3d::Random();  // deep
    DistanceCache cold;
    DistanceCache& cache = (k % 2 == 0) ? warm[{ia, ib}] : cold;
    DistanceResult r = computeDistance(*a.stpbv, pa, *b.stpbv, pb, cache, settings);
    if (kind == 3 && r.distance > 0) {
      // Touching: move b along the normal by the distance, then query again.
      pb.translation() += r.distance * r.normal;
      r = computeDistance(*a.stpbv, pa, *b.stpbv, pb, cache, settings);
      // The first answer is within GJK's tolerance (relative 1e-6, absolute 1e-9), and so is the
      // normal it moved along: the residual is of that order.
      EXPECT_LT(std::abs(r.distance), 3e-6 * reach + 2e-9) << "touching pair at " << k;
    }
    ++statuses[r.status];
    ASSERT_TRUE(std::isfinite(r.distance) && r.point_a.allFinite() && r.point_b.allFinite() &&
                r.normal.allFinite())
        << "pair " << k;
    EXPECT_NEAR(r.normal.norm(), 1.0, 1e-9);
    EXPECT_LE(r.iterations, cap);
    EXPECT_NE(r.status, DistanceStatus::InvalidInput);

    const double r_sum = a.stpbv->smallRadius() + b.stpbv->smallRadius();
    const double slack = r_sum + a.sagitta + b.sagitta;
    // FCL (libccd) is accurate to about 1e-6 m absolute, useless at the 1 mm scale: the FCL
    // checks run at the 1 m and 20 m scales (the same bodies: scale invariance covers the rest).
    if (reach < 1e-2) continue;
    const bool hulls_collide = test::fclCollide(*a.hull, pa, *b.hull, pb);
    if (hulls_collide) {
      // hull ⊕ ball(r) lies in the STP-BV: overlapping hulls mean overlapping volumes.
      EXPECT_LT(r.distance, 3e-6 * reach + 2e-6) << "pair " << k;  // FCL's accuracy
      ++sign_checked;
    } else if (r.distance < 0) {
      ++sign_checked;  // volumes may overlap while the hulls do not (within r + sagitta)
    }
    if (!hulls_collide) {
      const double d_hull = test::fclDistance(*a.hull, pa, *b.hull, pb);
      // Ours is an upper bound within a relative 1e-6 (GJK's default), FCL's about as accurate.
      const double tolerance = 2e-6 * (reach + d_hull) + 2e-6;
      if (d_hull > slack + tolerance) {
        EXPECT_LE(r.distance, d_hull - r_sum + tolerance) << "pair " << k;
        EXPECT_GE(r.distance, d_hull - slack - tolerance) << "pair " << k;
        ++separated_checked;
      }
    }
  }
  std::cout << "[ stpbv robustness ] " << kPairs << " pairs, " << separated_checked
            << " separated checked against FCL, " << sign_checked
            << " overlap signs checked; statuses:";
  for (const auto& [status, count] : statuses)
    std::cout << " " << toString(status) << "=" << count;
  std::cout << "\n";
  EXPECT_GT(separated_checked, 1000);
  EXPECT_GT(sign_checked, 1000);
  EXPECT_EQ(statuses[DistanceStatus::IterationCap], 0);
}

}  // namespace
}  // namespace clearance::geometry
