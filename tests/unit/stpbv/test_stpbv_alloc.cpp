// The support is on the real-time path: no heap allocation, from a warm or a cold hint, in the
// walk and in its brute-force fallback. Also prints the cost of a support call.

#include <gtest/gtest.h>

#include <chrono>
#include <random>

#include "alloc_counter.hpp"
#include "clearance/geometry/stpbv_builder.hpp"
#include "support_checks.hpp"

namespace cg = clearance::geometry;
namespace ct = clearance::testing;

TEST(StpBvSupport, DoesNotAllocate) {
  std::mt19937 engine(3);
  std::normal_distribution<double> normal(0.0, 0.05);
  std::vector<Eigen::Vector3d> points;
  for (int i = 0; i < 200; ++i)
    points.emplace_back(normal(engine), normal(engine), 2.0 * normal(engine));
  const cg::StpBv stpbv = cg::buildStpBv(points, {0.005, 1.0, true});
  const auto directions = ct::fibonacciDirections(2000);
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  {
    const clearance::testing::AllocationScope scope;
    cg::SupportHint hint;
    for (const auto& v : directions) {
      sum += stpbv.coreSupport(v, hint);
      cg::SupportHint cold;
      sum += stpbv.support(v, cold);
      sum += stpbv.coreSupportBruteForce(v);
      int steps = 0;
      sum.x() += stpbv.locatePatch(v, -1, &steps);
    }
    EXPECT_EQ(scope.allocations(), 0u);
  }
  EXPECT_TRUE(sum.allFinite());
}

TEST(StpBvSupport, CoherentWalkIsCheap) {
  std::mt19937 engine(4);
  std::normal_distribution<double> normal(0.0, 0.05);
  std::vector<Eigen::Vector3d> points;
  for (int i = 0; i < 200; ++i)
    points.emplace_back(normal(engine), normal(engine), 2.0 * normal(engine));
  const cg::StpBv stpbv = cg::buildStpBv(points, {0.005, 1.0, true});
  // A slowly turning direction, as successive GJK queries of a moving pair see it.
  const int count = 200000;
  std::vector<Eigen::Vector3d> path;
  for (int i = 0; i < count; ++i) {
    const double t = 1e-3 * i;
    path.push_back(Eigen::Vector3d(std::cos(t) * std::cos(0.3 * t), std::sin(t) * std::cos(0.3 * t),
                                   std::sin(0.3 * t)));
  }
  cg::SupportHint hint;
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  const auto start = std::chrono::steady_clock::now();
  for (const auto& v : path)
    sum += stpbv.coreSupport(v, hint);
  const double ns =
      std::chrono::duration<double, std::nano>(std::chrono::steady_clock::now() - start).count() /
      count;
  std::printf("coherent support: %.1f ns per call (%d patches)\n", ns, stpbv.patchCount());
  long total_steps = 0;
  int fallbacks = 0;
  int id = -1;
  for (const auto& v : path) {
    int steps = 0;
    id = stpbv.locatePatch(v, id, &steps);
    if (steps < 0)
      ++fallbacks;
    else
      total_steps += steps;
  }
  EXPECT_EQ(fallbacks, 0);
  EXPECT_LT(double(total_steps) / count, 1.5);  // the same patch or a neighbour almost always
  EXPECT_TRUE(sum.allFinite());
}

TEST(StpBvSupport, FarJumpsStartFromTheDirectionGrid) {
  // EPA's and a cold GJK's directions jump across the body: from a cold hint, or from the hint
  // of an unrelated direction, the walk restarts from the direction grid and finds the patch
  // of the brute-force scan in a few steps, never falling back to the scan. A float32 ellipsoid
  // of 2000 vertices (12k patches, all tiny), as a scanned link's hull.
  std::vector<Eigen::Vector3d> points;
  const int n = 2000;
  for (int i = 0; i < n; ++i) {
    const double z = 1.0 - 2.0 * (i + 0.5) / n, rho = std::sqrt(1 - z * z), a = 2.39996323 * i;
    points.emplace_back(static_cast<float>(0.12 * rho * std::cos(a)),
                        static_cast<float>(0.08 * rho * std::sin(a)), static_cast<float>(0.06 * z));
  }
  const cg::StpBv stpbv = cg::buildStpBv(points, {0.005, 1.0, true});
  std::mt19937 engine(11);
  std::normal_distribution<double> normal(0.0, 1.0);
  std::uniform_int_distribution<int> patch_of(0, stpbv.patchCount() - 1);
  long total_steps = 0;
  int fallbacks = 0, queries = 0;
  double worst = 0.0;
  for (int i = 0; i < 4000; ++i) {
    const Eigen::Vector3d v =
        Eigen::Vector3d(normal(engine), normal(engine), normal(engine)).normalized();
    for (const int hint : {-1, patch_of(engine)}) {
      int steps = 0;
      cg::SupportHint h;
      h.feature = hint;
      const Eigen::Vector3d walked = stpbv.coreSupport(v, h);
      stpbv.locatePatch(v, hint, &steps);
      worst = std::max(worst, v.dot(stpbv.coreSupportBruteForce(v)) - v.dot(walked));
      ++queries;
      if (steps < 0)
        ++fallbacks;
      else
        total_steps += steps;
    }
  }
  std::printf("far jumps: %.1f walk steps per query (%d patches)\n", double(total_steps) / queries,
              stpbv.patchCount());
  EXPECT_EQ(fallbacks, 0);
  EXPECT_LE(worst, 1e-12);                        // the walk's patch supports as far as the scan's
  EXPECT_LT(double(total_steps) / queries, 8.0);  // 2 from a far hint, then a few from the grid
}
