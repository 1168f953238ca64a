// The builder against the reference generator: for each of the 35 JVRC-1 bodies, our STP-BV of
// the hull file and the reference STP-BV (sch-creator, r = 0.005, R = 1) have the same support to
// 1e-6 m in 10^4 directions.

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <string>

#include "clearance/geometry/sch_io.hpp"
#include "clearance/geometry/stpbv_builder.hpp"
#include "shared_data.hpp"
#include "support_checks.hpp"

namespace cg = clearance::geometry;
namespace ct = clearance::testing;

namespace {

constexpr double kSupportAgreement = 1e-6;  // m, the reference generator's own precision

std::vector<std::string> jvrcBodies(const std::string& reference_dir) {
  std::vector<std::string> bodies;
  for (const auto& entry : std::filesystem::directory_iterator(reference_dir)) {
    const std::string name = entry.path().filename().string();
    if (entry.path().extension() == ".txt") bodies.push_back(name.substr(0, name.size() - 4));
  }
  std::sort(bodies.begin(), bodies.end());
  return bodies;
}

}  // namespace

TEST(StpBvReference, AllJvrc1BodiesMatchTheReferenceSupport) {
  CLEARANCE_REQUIRE_SHARED(reference_dir, "data/sch-reference/jvrc1");
  CLEARANCE_REQUIRE_SHARED(hull_dir, "models/jvrc1/convex/jvrc1");
  const std::vector<std::string> bodies = jvrcBodies(reference_dir);
  ASSERT_EQ(bodies.size(), 35u);
  const auto directions = ct::fibonacciDirections(10000);
  double worst_overall = 0.0;
  for (const std::string& body : bodies) {
    SCOPED_TRACE(body);
    const auto points = cg::readPolyhedronPoints(hull_dir + "/" + body + "-ch.txt");
    cg::StpBvBuildReport report;
    const cg::StpBv ours = cg::buildStpBv(points, cg::StpBvOptions{0.005, 1.0, false}, &report);
    const cg::StpBv reference = cg::readStpBvText(reference_dir + "/" + body + ".txt");
    EXPECT_FALSE(report.R_enlarged);
    EXPECT_EQ(ours.smallSphereCount(), reference.smallSphereCount());
    double worst = 0.0;
    cg::SupportHint hint_ours;
    cg::SupportHint hint_reference;
    for (const auto& v : directions) {
      const Eigen::Vector3d a = ours.support(v, hint_ours);
      const Eigen::Vector3d b = reference.coreSupportBruteForce(v) + reference.margin() * v;
      worst = std::max(worst, (a - b).norm());
    }
    worst_overall = std::max(worst_overall, worst);
    EXPECT_LE(worst, kSupportAgreement) << body << ": worst support difference " << worst << " m";
    std::printf("%-16s vertices %3d/%3d  small %3d  big %3d  tori %3d  worst %.3g m\n",
                body.c_str(), report.small_spheres, report.hull_vertices, ours.smallSphereCount(),
                ours.bigSphereCount(), ours.realTorusCount(), worst);
  }
  std::printf("worst support difference over the 35 bodies: %.3g m\n", worst_overall);
}

// The volume bounds of the issue on the real bodies: in 10^4 directions,
// h_hull + r <= h_stpbv <= h_hull + r + (largest sagitta of its big spheres).
TEST(StpBvReference, Jvrc1VolumesLieBetweenTheGrownHullAndItsSagittaBound) {
  CLEARANCE_REQUIRE_SHARED(hull_dir, "models/jvrc1/convex/jvrc1");
  CLEARANCE_REQUIRE_SHARED(reference_dir, "data/sch-reference/jvrc1");
  const auto directions = ct::fibonacciDirections(10000);
  constexpr double kRounding = 1e-12;  // m
  for (const std::string& body : jvrcBodies(reference_dir)) {
    SCOPED_TRACE(body);
    const auto points = cg::readPolyhedronPoints(hull_dir + "/" + body + "-ch.txt");
    const cg::StpBv stpbv = cg::buildStpBv(points, cg::StpBvOptions{0.005, 1.0, false});
    const double sagitta = stpbv.largestSagitta();
    double tightest_gap = 1e9;  // smallest margin left below the upper bound (m)
    cg::SupportHint hint;
    for (const auto& v : directions) {
      double h_hull = -1e9;
      for (const auto& p : points)
        h_hull = std::max(h_hull, p.dot(v));
      const double h = stpbv.support(v, hint).dot(v);
      EXPECT_GE(h, h_hull + stpbv.smallRadius() - kRounding);
      EXPECT_LE(h, h_hull + stpbv.smallRadius() + sagitta + kRounding);
      tightest_gap = std::min(tightest_gap, h_hull + stpbv.smallRadius() + sagitta - h);
    }
    EXPECT_GE(tightest_gap, -kRounding);
  }
}
