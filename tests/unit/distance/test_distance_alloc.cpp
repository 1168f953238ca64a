// computeDistance allocates nothing: separated, shallow and deep cases, warm and cold.

#include <gtest/gtest.h>

#include <clearance/geometry/sch_io.hpp>
#include "../../common/shared_data.hpp"
#include "alloc_counter.hpp"
#include "distance_test_helpers.hpp"

namespace clearance::geometry {
namespace {

using Eigen::Isometry3d;
using Eigen::Vector3d;

TEST(DistanceAlloc, NoAllocationInComputeDistance) {
  std::mt19937_64 rng(17);
  const ConvexPolytope polytope_a =
      ConvexPolytope::fromPoints(test::ellipsoidPoints(rng, 100, Vector3d(0.1, 0.2, 0.15)));
  const ConvexPolytope polytope_b =
      ConvexPolytope::fromPoints(test::ellipsoidPoints(rng, 100, Vector3d(0.15, 0.1, 0.1)), 0.01);
  const Sphere sphere(0.1);
  const Box box(0.2, 0.3, 0.1);
  const Capsule capsule(0.05, 0.3);
  const std::vector<const ConvexShape*> shapes = {&polytope_a, &polytope_b, &sphere, &box,
                                                  &capsule};
  std::vector<Isometry3d> poses;
  for (int i = 0; i < 400; ++i)
    poses.push_back(test::randomPose(rng, 0.2));
  std::vector<DistanceCache> caches(shapes.size() * shapes.size());
  double checksum = 0.0;
  int deep = 0;

  testing::AllocationScope scope;
  for (size_t k = 0; k + 1 < poses.size(); ++k)
    for (size_t i = 0; i < shapes.size(); ++i)
      for (size_t j = 0; j < shapes.size(); ++j) {
        const DistanceResult r = computeDistance(*shapes[i], poses[k], *shapes[j], poses[k + 1],
                                                 caches[i * shapes.size() + j]);
        checksum += r.distance;
        deep += r.status == DistanceStatus::DeepPenetration;
      }
  EXPECT_EQ(scope.allocations(), 0u);
  EXPECT_TRUE(std::isfinite(checksum));
  EXPECT_GT(deep, 100);  // EPA was exercised
}

TEST(DistanceAlloc, NoAllocationBetweenStpBvs) {
  CLEARANCE_REQUIRE_SHARED(head_path, "data/sch-reference/jvrc1/NECK_P_S.txt");
  CLEARANCE_REQUIRE_SHARED(wrist_path, "data/sch-reference/jvrc1/R_WRIST_Y_S.txt");
  const StpBv head = readStpBvText(head_path);
  const StpBv wrist = readStpBvText(wrist_path);
  std::mt19937_64 rng(3);
  std::vector<Isometry3d> poses;
  for (int i = 0; i < 1000; ++i)
    poses.push_back(test::randomPose(rng, 0.15));
  DistanceCache cache;
  double checksum = 0.0;
  testing::AllocationScope scope;
  for (size_t k = 0; k + 1 < poses.size(); ++k)
    checksum += computeDistance(head, poses[k], wrist, poses[k + 1], cache).distance;
  EXPECT_EQ(scope.allocations(), 0u);
  EXPECT_TRUE(std::isfinite(checksum));
}

}  // namespace
}  // namespace clearance::geometry
