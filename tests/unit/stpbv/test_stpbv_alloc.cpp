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
