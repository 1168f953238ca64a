// The curvature steps of the distance (DistanceSettings::curvature_steps) against GJK alone on
// JVRC-1 STP-BV pairs: along 200 Hz paths (where they serve) and at random poses with a stale
// warm cache (where they must fail safely). Both answers are certified by the same duality-gap
// rule, so they agree to twice the tolerance; at a tight tolerance the witnesses agree too.

#include <gtest/gtest.h>

#include <random>

#include "clearance/geometry/distance.hpp"
#include "clearance/geometry/sch_io.hpp"
#include "clearance/geometry/stpbv_builder.hpp"
#include "distance_test_helpers.hpp"
#include "shared_data.hpp"

namespace clearance::geometry {
namespace {

struct PairCase {
  const char* a;
  const char* b;
  double offset;  // m, centre distance keeping them apart
};
constexpr PairCase kCases[] = {{"NECK_P_S", "R_WRIST_Y_S", 0.35},
                               {"R_WRIST_Y_S", "WAIST_R_S", 0.60},
                               {"L_ELBOW_P_S", "L_HIP_Y_S", 0.45}};

std::vector<Eigen::Isometry3d> smoothPath(int n, double offset) {
  std::vector<Eigen::Isometry3d> out;
  for (int k = 0; k < n; ++k) {
    const double t = k * 0.005;
    out.push_back(test::makePose(
        Eigen::Vector3d(offset + 0.05 * std::sin(2.0 * t), 0.1 * std::sin(3.1 * t),
                        0.08 * std::cos(2.3 * t)),
        Eigen::Quaterniond(Eigen::AngleAxisd(1.5 * std::sin(1.3 * t), Eigen::Vector3d::UnitZ()) *
                           Eigen::AngleAxisd(1.2 * std::cos(1.7 * t), Eigen::Vector3d::UnitX()))));
  }
  return out;
}

std::vector<Eigen::Isometry3d> randomPoses(int n, double offset) {
  std::mt19937_64 rng(17);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<Eigen::Isometry3d> out;
  for (int k = 0; k < n; ++k) {
    const Eigen::Vector3d dir = Eigen::Vector3d(u(rng), u(rng), u(rng)).normalized();
    out.push_back(test::makePose((offset + 0.05 + 0.1 * u(rng)) * dir, test::randomRotation(rng)));
  }
  return out;
}

/// Compares with and without curvature steps; `quick_with` / `quick_without` receive the share
/// of queries answered within two support queries of each shape.
void compare(const StpBv& a, const StpBv& b, const std::vector<Eigen::Isometry3d>& poses,
             DistanceSettings settings, bool tight, double* quick_with, double* quick_without) {
  DistanceSettings without = settings;
  without.curvature_steps = 0;
  DistanceCache cache_with, cache_without;
  long iterations_with = 0, iterations_without = 0;
  for (const auto& pose : poses) {
    const auto r1 =
        computeDistance(a, Eigen::Isometry3d::Identity(), b, pose, cache_with, settings);
    const auto r0 =
        computeDistance(a, Eigen::Isometry3d::Identity(), b, pose, cache_without, without);
    ASSERT_EQ(r1.status, r0.status);
    if (r0.status != DistanceStatus::Separated) continue;  // a random pose may overlap: EPA's case
    iterations_with += r1.iterations <= 2 ? 1 : 0;
    iterations_without += r0.iterations <= 2 ? 1 : 0;
    const double core = r0.distance + a.margin() + b.margin();
    const double tolerance =
        std::max(settings.absolute_tolerance, settings.relative_tolerance * core);
    EXPECT_NEAR(r1.distance, r0.distance, 2 * tolerance + 1e-15);
    if (tight) {
      EXPECT_LT((r1.normal - r0.normal).norm(), 1e-5);
      EXPECT_LT((r1.point_a - r0.point_a).norm(), 1e-5);
      EXPECT_LT((r1.point_b - r0.point_b).norm(), 1e-5);
    }
    // Both are consistent results: point_a - point_b = distance * normal.
    EXPECT_LT((r1.point_a - r1.point_b - r1.distance * r1.normal).norm(), 1e-9);
  }
  *quick_with = static_cast<double>(iterations_with) / poses.size();
  *quick_without = static_cast<double>(iterations_without) / poses.size();
}

class CurvatureSteps : public ::testing::TestWithParam<int> {
 protected:
  void SetUp() override {
    const PairCase& c = kCases[GetParam()];
    const auto fa =
        testing::sharedFile(std::string("models/jvrc1/convex/jvrc1/") + c.a + "-ch.txt");
    const auto fb =
        testing::sharedFile(std::string("models/jvrc1/convex/jvrc1/") + c.b + "-ch.txt");
    if (!fa || !fb) GTEST_SKIP() << "JVRC-1 hulls not found: set CLEARANCE_SHARED";
    StpBvOptions options;
    options.r = 0.005;
    options.R = 1.0;
    a_ = std::make_unique<StpBv>(buildStpBv(readPolyhedronPoints(*fa), options));
    b_ = std::make_unique<StpBv>(buildStpBv(readPolyhedronPoints(*fb), options));
    offset_ = c.offset;
  }
  std::unique_ptr<StpBv> a_, b_;
  double offset_ = 0;
};

// Their speed is the benchmark's business (clearance_proximity_bench); here they must agree.
TEST_P(CurvatureSteps, AgreeWithGjkAlongAPath) {
  double with = 0, without = 0;
  compare(*a_, *b_, smoothPath(2000, offset_), DistanceSettings{}, false, &with, &without);
  std::cout << "[ curvature ] queries answered within 2 support queries: " << 100 * with
            << " % with, " << 100 * without << " % without\n";
}

TEST_P(CurvatureSteps, AgreeWithGjkAtATightTolerance) {
  DistanceSettings tight;
  tight.relative_tolerance = 1e-12;
  tight.absolute_tolerance = 1e-14;
  tight.max_iterations = 200;
  double with = 0, without = 0;
  compare(*a_, *b_, smoothPath(500, offset_), tight, true, &with, &without);
}

TEST_P(CurvatureSteps, FailSafelyFromAStaleCacheAtRandomPoses) {
  double with = 0, without = 0;
  compare(*a_, *b_, randomPoses(2000, offset_), DistanceSettings{}, false, &with, &without);
  EXPECT_GT(with + without, 0.0);  // some separated poses were compared
}

// The back-off (DistanceCache::curvature_skip): a pair whose steps miss skips them for 1, 3, 7
// and then 15 queries, and a success ends the back-off; a step that finds the cores touching
// leaves it unchanged. A stale cache at random poses makes them miss; the smooth path after it lets
// them succeed again. Every answer still agrees with GJK's.
TEST_P(CurvatureSteps, BackOffDoublesAfterMissesAndEndsAtASuccess) {
  std::vector<Eigen::Isometry3d> poses = randomPoses(200, offset_);
  const auto path = smoothPath(600, offset_);
  poses.insert(poses.end(), path.begin(), path.end());
  DistanceSettings without;
  without.curvature_steps = 0;
  DistanceCache cache, cache_without;
  int misses = 0, successes = 0, skipped = 0, touching = 0, longest = 0;
  for (const auto& pose : poses) {
    const int skip = cache.curvature_skip, backoff = cache.curvature_backoff;
    const bool tries = cache.valid && skip == 0;
    const auto r = computeDistance(*a_, Eigen::Isometry3d::Identity(), *b_, pose, cache);
    const auto r0 =
        computeDistance(*a_, Eigen::Isometry3d::Identity(), *b_, pose, cache_without, without);
    ASSERT_EQ(r.status, r0.status);
    if (r.status == DistanceStatus::Separated) {
      EXPECT_NEAR(r.distance, r0.distance, 2e-6 * (r0.distance + 0.01) + 1e-15);
    }
    if (!tries) {
      if (skip > 0) {
        ++skipped;
        EXPECT_EQ(cache.curvature_skip, skip - 1);
        EXPECT_EQ(cache.curvature_backoff, backoff);
      }
      continue;
    }
    const int grown = std::min(2 * backoff + 1, kCurvatureMaxSkip);
    if (cache.curvature_backoff == 0) {
      ++successes;
      EXPECT_EQ(cache.curvature_skip, 0);
    } else if (cache.curvature_skip == 0) {
      // A step's normal found the cores touching: GJK and EPA's case, the back-off unchanged.
      ++touching;
      EXPECT_EQ(cache.curvature_backoff, backoff);
    } else {
      ++misses;
      EXPECT_EQ(cache.curvature_backoff, grown);
      EXPECT_EQ(cache.curvature_skip, grown);
      longest = std::max(longest, grown);
    }
  }
  EXPECT_GT(misses, 0);
  EXPECT_GT(successes, 0);
  EXPECT_GT(skipped, 0);
  EXPECT_EQ(cache.curvature_backoff, 0) << "the smooth path ends with the steps succeeding";
  std::cout << "[ back-off ] " << misses << " misses, " << successes << " successes, " << skipped
            << " queries skipped them, longest skip " << longest << ", " << touching
            << " found the cores touching\n";
}

INSTANTIATE_TEST_SUITE_P(Jvrc1Pairs, CurvatureSteps, ::testing::Values(0, 1, 2));

}  // namespace
}  // namespace clearance::geometry
