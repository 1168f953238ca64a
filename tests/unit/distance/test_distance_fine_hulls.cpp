// Warm queries on fine STP-BVs: two float32 ellipsoid hulls of 2000 vertices, whose patches are a
// few millimetres wide. GJK's patch-pair certificate (gjk.cpp) must end separated queries early
// (measured on this test's path: 5.3 support queries a query without it, 3.1 with it), the
// secant curvature steps must save supports where the pair comes within millimetres, and EPA's
// warm seeding (epa.cpp) must shorten deep queries; none may change an answer: every result
// agrees with a cold query or with the run without it. The certificate's building block, StpBv::coreSupportOnHintPatch, answers only
// inside the hint's region, and then exactly.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <random>
#include <vector>

#include "clearance/geometry/distance.hpp"
#include "clearance/geometry/stpbv_builder.hpp"
#include "distance_test_helpers.hpp"

namespace clearance::geometry {
namespace {

/// `count` float32-rounded points on an ellipsoid (a Fibonacci lattice): all hull vertices.
std::vector<Eigen::Vector3d> fineEllipsoid(int count, const Eigen::Vector3d& axes) {
  std::vector<Eigen::Vector3d> points;
  const double golden = M_PI * (3.0 - std::sqrt(5.0));
  for (int i = 0; i < count; ++i) {
    const double z = 1.0 - 2.0 * (i + 0.5) / count;
    const double rho = std::sqrt(1.0 - z * z), angle = golden * i;
    const Eigen::Vector3f p(static_cast<float>(axes.x() * rho * std::cos(angle)),
                            static_cast<float>(axes.y() * rho * std::sin(angle)),
                            static_cast<float>(axes.z() * z));
    points.push_back(p.cast<double>());
  }
  return points;
}

class FineHulls : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    StpBvOptions options;
    options.r = 0.005;
    options.R = 1.0;
    a_ = new StpBv(buildStpBv(fineEllipsoid(2000, {0.12, 0.08, 0.06}), options));
    b_ = new StpBv(buildStpBv(fineEllipsoid(2000, {0.10, 0.07, 0.05}), options));
  }
  static void TearDownTestSuite() {
    delete a_;
    delete b_;
  }
  static StpBv* a_;
  static StpBv* b_;
};
StpBv* FineHulls::a_ = nullptr;
StpBv* FineHulls::b_ = nullptr;

/// b turning about a slowly turning axis by 0.01 rad a step while its centre circles a at 0.24 m
/// to 0.30 m: separated throughout (at least 5 mm apart), the closest patches changing at every
/// step.
std::vector<Eigen::Isometry3d> turningPath(int n) {
  std::vector<Eigen::Isometry3d> out;
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  for (int k = 0; k < n; ++k) {
    const double t = 0.01 * k;
    const Eigen::Vector3d axis =
        Eigen::Vector3d(std::sin(0.7 * t), 1.0, std::cos(0.3 * t)).normalized();
    rotation = Eigen::AngleAxisd(0.01, axis).toRotationMatrix() * rotation;
    const Eigen::Vector3d direction =
        Eigen::Vector3d(std::cos(0.5 * t), std::sin(0.5 * t), 0.3 * std::sin(0.2 * t)).normalized();
    Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
    pose.linear() = rotation;
    pose.translation() = (0.27 + 0.03 * std::sin(1.3 * t)) * direction;
    out.push_back(pose);
  }
  return out;
}

TEST_F(FineHulls, WarmQueriesEndEarlyAndAgreeWithAColdTightQuery) {
  DistanceSettings tight;
  tight.relative_tolerance = 1e-12;
  tight.absolute_tolerance = 1e-14;
  tight.max_iterations = 1000;
  DistanceCache cache;
  long supports = 0;
  int queries = 0;
  double worst_distance = 0.0, worst_normal = 0.0;
  for (const auto& pose : turningPath(1500)) {
    const auto r = computeDistance(*a_, Eigen::Isometry3d::Identity(), *b_, pose, cache);
    DistanceCache cold;
    const auto ref = computeDistance(*a_, Eigen::Isometry3d::Identity(), *b_, pose, cold, tight);
    ASSERT_EQ(r.status, DistanceStatus::Separated);
    ASSERT_EQ(ref.status, DistanceStatus::Separated);
    // GJK's rule bounds the gap by 1e-6 of the core distance; the reference is exact to 1e-12.
    const double core = ref.distance + a_->margin() + b_->margin();
    EXPECT_NEAR(r.distance, ref.distance, 1e-6 * core + 1e-12);
    EXPECT_LT((r.point_a - r.point_b - r.distance * r.normal).norm(), 1e-9);
    worst_distance = std::max(worst_distance, std::abs(r.distance - ref.distance));
    worst_normal = std::max(worst_normal, (r.normal - ref.normal).norm());
    supports += r.iterations;
    ++queries;
  }
  const double mean = static_cast<double>(supports) / queries;
  std::cout << "[ certificate ] " << queries << " warm queries: " << mean
            << " support queries each; largest |distance - tight cold distance| " << worst_distance
            << " m, largest normal difference " << worst_normal << "\n";
  // Without the certificate this path takes 5.3.
  EXPECT_LT(mean, 4.0);
  EXPECT_LT(worst_normal, 2e-3);
}

// The secant curvature steps (DistanceSettings::curvature_secant): on patches this fine the
// plain steps, aimed at the patches' own centres 1 m behind the surface, miss; steps aimed at
// centres from the measured curvature certify more queries. Along the path above, brought to
// 1 mm-5 cm of a, they must save support queries (measured: 4.1 a query with them, 4.5 without)
// and answer the same: both are certified by one duality gap.
TEST_F(FineHulls, SecantCurvatureStepsSaveSupportsAndAnswerTheSame) {
  DistanceSettings plain;
  plain.curvature_secant = false;
  DistanceCache secant_cache, plain_cache;
  long with_secant = 0, without = 0;
  int queries = 0;
  double worst = 0.0, reach = 0.27, last = 0.05;
  for (Eigen::Isometry3d pose : turningPath(1500)) {
    // The signed distance swept between 1 mm and 5 cm and back every 400 queries, at most
    // 2 mm of approach a query (the tails benchmark's separated regime).
    const int phase = queries % 400;
    const double wanted = 0.001 + 0.049 * std::abs(phase - 200) / 200.0;
    reach += std::clamp(0.5 * (wanted - last), -0.002, 0.002);
    pose.translation() *= reach / pose.translation().norm();
    const auto s = computeDistance(*a_, Eigen::Isometry3d::Identity(), *b_, pose, secant_cache);
    const auto p =
        computeDistance(*a_, Eigen::Isometry3d::Identity(), *b_, pose, plain_cache, plain);
    ASSERT_EQ(s.status, DistanceStatus::Separated);
    ASSERT_EQ(p.status, DistanceStatus::Separated);
    const double core = p.distance + a_->margin() + b_->margin();
    EXPECT_NEAR(s.distance, p.distance, 2e-6 * core);
    worst = std::max(worst, std::abs(s.distance - p.distance));
    last = s.distance;
    with_secant += s.iterations;
    without += p.iterations;
    ++queries;
  }
  const double mean_secant = static_cast<double>(with_secant) / queries;
  const double mean_plain = static_cast<double>(without) / queries;
  std::cout << "[ secant ] " << queries << " warm queries: " << mean_secant
            << " support queries each with the secant steps, " << mean_plain
            << " without; largest distance difference " << worst << " m\n";
  EXPECT_LT(mean_secant, 0.95 * mean_plain);
}

// EPA's warm seeding (DistanceSettings::epa_seed_directions): a warm deep query starts its
// polytope around the last normal. Along a path that keeps the cores 0-2 cm into each other (a
// feedback on the last depth, as in the tails benchmark) it needs far fewer supports than
// without the seeding, and its depth is EPA's all the same: it agrees with a cold query's.
TEST_F(FineHulls, WarmDeepQueriesSeedEpaAndAgreeWithColdOnes) {
  DistanceSettings unseeded;
  unseeded.epa_seed_directions = 0;
  DistanceCache seeded_cache, unseeded_cache;
  long seeded = 0, plain = 0;
  int queries = 0;
  double worst = 0.0, reach = 0.2, last = -0.02;
  for (Eigen::Isometry3d pose : turningPath(800)) {
    // Core depth 1 cm (signed distance -2 cm with both 5 mm margins), within +-1 cm.
    reach += std::clamp(0.5 * (-0.02 + 0.01 * std::sin(0.05 * queries) - last), -0.002, 0.002);
    pose.translation() *= reach / pose.translation().norm();
    const auto r = computeDistance(*a_, Eigen::Isometry3d::Identity(), *b_, pose, seeded_cache);
    const auto u =
        computeDistance(*a_, Eigen::Isometry3d::Identity(), *b_, pose, unseeded_cache, unseeded);
    DistanceCache fresh;
    const auto ref = computeDistance(*a_, Eigen::Isometry3d::Identity(), *b_, pose, fresh);
    last = r.distance;
    ++queries;
    if (ref.status != DistanceStatus::DeepPenetration) continue;
    ASSERT_EQ(r.status, DistanceStatus::DeepPenetration);
    // Both stop within 1e-6 of the depth (DistanceSettings::epa_relative_tolerance).
    EXPECT_NEAR(r.distance, ref.distance, 2e-6 * std::abs(ref.distance) + 1e-12);
    worst = std::max(worst, std::abs(r.distance - ref.distance));
    seeded += r.iterations;
    plain += u.iterations;
  }
  std::cout << "[ epa seeding ] " << queries << " queries: " << seeded << " support queries "
            << "seeded, " << plain << " unseeded on the deep ones; largest depth difference "
            << worst << " m\n";
  EXPECT_GT(plain, 0);
  EXPECT_LT(seeded, 0.8 * plain);
}

// coreSupportOnHintPatch answers exactly when the direction lies in the hint's region, and
// refuses otherwise; the brute-force scan is the reference.
TEST_F(FineHulls, SupportOnTheHintPatchIsExactInsideItsRegionAndRefusedOutside) {
  std::mt19937_64 rng(5);
  std::normal_distribution<double> normal(0.0, 1.0);
  int answered = 0, refused = 0;
  for (int k = 0; k < 3000; ++k) {
    const Eigen::Vector3d v = Eigen::Vector3d(normal(rng), normal(rng), normal(rng)).normalized();
    // The hint: the patch of a nearby direction (0.005 rad away: the same patch or a neighbour).
    const Eigen::Vector3d near =
        (v + 0.005 * Eigen::Vector3d(normal(rng), normal(rng), normal(rng))).normalized();
    SupportHint hint;
    a_->coreSupport(near, hint);
    int exact_patch = -1;
    const Eigen::Vector3d exact = a_->coreSupportBruteForce(v, &exact_patch);
    Eigen::Vector3d support;
    if (a_->coreSupportOnHintPatch(v, hint, support)) {
      ++answered;
      EXPECT_LT((support - exact).norm(), 1e-10);
    } else {
      ++refused;
      EXPECT_NE(hint.feature, exact_patch) << "refused a direction inside the hint's own region";
    }
  }
  EXPECT_GT(answered, 100);
  EXPECT_GT(refused, 100);
  SupportHint none;
  Eigen::Vector3d support;
  EXPECT_FALSE(a_->coreSupportOnHintPatch(Eigen::Vector3d::UnitX(), none, support));
}

}  // namespace
}  // namespace clearance::geometry
