// The distance gradient dδ/dq of METHOD.md eq. 1-3 against central finite differences, and its
// continuity through face-parallel configurations (the paper's Fig. 4).

#include <gtest/gtest.h>

#include "clearance/geometry/shapes.hpp"
#include "clearance/geometry/stpbv_builder.hpp"
#include "clearance/model/kinematics.hpp"
#include "clearance/model/urdf_loader.hpp"
#include "proximity_fixture.hpp"

namespace clearance {
namespace {

using proximity::ProximityData;

/// GJK run to a tight tolerance, so finite differences of δ resolve the gradient.
geometry::DistanceSettings tightSettings() {
  geometry::DistanceSettings s;
  s.relative_tolerance = 1e-13;
  s.absolute_tolerance = 1e-14;
  s.max_iterations = 200;
  return s;
}

double pairDistance(const proximity::ProximityModel& pm, const model::Model& m,
                    const Eigen::VectorXd& q, const proximity::BodyPair& p) {
  model::Data d(m);
  model::forwardKinematics(m, d, q);
  const auto& A = pm.bodies()[p.a];
  const auto& B = pm.bodies()[p.b];
  Eigen::Isometry3d Ta = Eigen::Isometry3d::Identity(), Tb = Eigen::Isometry3d::Identity();
  Ta.linear() = d.link_rotation[A.link_index];
  Ta.translation() = d.link_position[A.link_index];
  Tb.linear() = d.link_rotation[B.link_index];
  Tb.translation() = d.link_position[B.link_index];
  geometry::DistanceCache cache;
  return geometry::computeDistance(*A.volume, Ta, *B.volume, Tb, cache, tightSettings()).distance;
}

// Norm and floor of the check: ||g - g_fd||_2 <= kRelative * ||g_fd||_2 + kAbsoluteFloor.
// The floor covers the finite difference itself: GJK's 1e-14 m tolerance over a 2e-6 rad
// span is 5e-9 m/rad, truncation (step² × third derivative, curvature up to 1/r = 200 /m)
// a few 1e-9.
constexpr double kRelative = 1e-5;
constexpr double kAbsoluteFloor = 1e-7;
constexpr double kStep = 1e-6;

class GradientOnJvrc : public ::testing::TestWithParam<bool> {};

TEST_P(GradientOnJvrc, MatchesCentralFiniteDifferences) {
  const bool floating = GetParam();
  const std::string robot = testing::jvrcRobotSection(floating);
  if (robot.empty()) GTEST_SKIP() << "JVRC-1 not found: set CLEARANCE_SHARED to the shared/ folder";
  const auto path =
      testing::writeDeployment(robot +
                                   "proximity:\n  cache: none\n  monitoring_distance: 10\n  "
                                   "activation_distance: 0.01\n  pairs:\n    mode: all\n",
                               "grad");
  auto setup = proximity::buildProximitySetup(clearance::config::loadDeploymentConfig(path));
  const model::Model& m = setup.robot.model;
  proximity::ProximitySettings settings;
  settings.monitoring_distance = 10.0;
  settings.distance = tightSettings();
  const proximity::ProximityModel pm(setup.proximity->bodies(), setup.proximity->pairs(), m.nv, 0,
                                     settings);
  ProximityData data(pm);
  model::Data kin(m);
  proximity::ObstacleSet none(0);
  int checked = 0;
  double worst_ratio = 0.0;
  Eigen::VectorXd qp(m.nq), qm(m.nq), dv(m.nv), fd(m.nv);
  for (int k = 0; k < 6; ++k) {
    const Eigen::VectorXd q = model::randomConfiguration(m, 900 + k);
    model::forwardKinematics(m, kin, q);
    proximity::computeProximity(pm, m, kin, none, data);
    // Every 9th pair, so that each configuration covers all regions of the body.
    for (size_t i = k % 9; i < data.self_pairs.size(); i += 9) {
      const auto& r = data.self_pairs[i];
      if (!r.exact || r.distance < 1e-3) continue;  // separated pairs only
      for (int c = 0; c < m.nv; ++c) {
        dv.setZero();
        dv[c] = 1.0;
        model::integrate(m, q, dv, kStep, qp);
        model::integrate(m, q, dv, -kStep, qm);
        const auto& p = pm.pairs().pairs[i];
        fd[c] = (pairDistance(pm, m, qp, p) - pairDistance(pm, m, qm, p)) / (2 * kStep);
      }
      const double err = (r.gradient - fd).norm();
      const double allowed = kRelative * fd.norm() + kAbsoluteFloor;
      EXPECT_LE(err, allowed) << pm.bodies()[r.body_a].link << " / " << pm.bodies()[r.body_b].link
                              << " at config " << k;
      worst_ratio = std::max(worst_ratio, err / allowed);
      ++checked;
    }
  }
  EXPECT_GE(checked, 100);
  std::cout << "[ gradient ] " << checked
            << " pairs checked, worst error / allowed = " << worst_ratio << "\n";
}

INSTANTIATE_TEST_SUITE_P(Base, GradientOnJvrc, ::testing::Values(false, true),
                         [](const ::testing::TestParamInfo<bool>& p) {
                           return p.param ? "floating" : "fixed";
                         });

// Fig. 4: along a path through a face-parallel configuration, the gradient of the polyhedral
// distance jumps (the witness point leaps from one corner to the other) while the STP-BV's moves
// continuously: its largest jump per step shrinks with the step.
double largestGradientJump(const geometry::ConvexShape& a, const geometry::ConvexShape& b,
                           double step) {
  // Box a turns by theta about the world z axis through (0, 0, 0); box b sits 0.3 m away along x.
  // dδ/dθ = n · (z × (p_a - 0)), the rotation column of eq. 2-3.
  geometry::DistanceCache cache;
  const Eigen::Isometry3d Tb(Eigen::Translation3d(0.3, 0.0, 0.0));
  double previous = 0.0, largest = 0.0;
  bool first = true;
  for (double theta = -0.1; theta <= 0.1 + 1e-12; theta += step) {
    const Eigen::Isometry3d Ta(Eigen::AngleAxisd(theta, Eigen::Vector3d::UnitZ()));
    const auto r = geometry::computeDistance(a, Ta, b, Tb, cache, tightSettings());
    const double g = r.normal.dot(Eigen::Vector3d::UnitZ().cross(r.point_a));
    if (!first) largest = std::max(largest, std::abs(g - previous));
    previous = g;
    first = false;
  }
  return largest;
}

TEST(GradientContinuity, StpBvShrinksWithTheStepPolyhedronDoesNot) {
  const geometry::Box box(0.1, 0.2, 0.1);
  std::vector<Eigen::Vector3d> corners;
  for (int i = 0; i < 8; ++i)
    corners.emplace_back(i & 1 ? 0.05 : -0.05, i & 2 ? 0.1 : -0.1, i & 4 ? 0.05 : -0.05);
  const auto polytope = geometry::ConvexPolytope::fromPoints(corners);
  geometry::StpBvOptions options;
  options.r = 0.005;
  options.R = 1.0;
  const geometry::StpBv stpbv = geometry::buildStpBv(corners, options);

  const double poly_coarse = largestGradientJump(polytope, box, 1e-3);
  const double poly_fine = largestGradientJump(polytope, box, 1e-5);
  const double stp_coarse = largestGradientJump(stpbv, stpbv, 1e-3);
  const double stp_fine = largestGradientJump(stpbv, stpbv, 1e-5);
  std::cout << "[ continuity ] largest jump per step: polyhedral " << poly_coarse << " -> "
            << poly_fine << ", STP-BV " << stp_coarse << " -> " << stp_fine
            << " (step 1e-3 -> 1e-5 rad)\n";
  // The polyhedral jump is the corner-to-corner leap (about the box half-width 0.1 m): it stays.
  EXPECT_GT(poly_fine, 0.05);
  EXPECT_GT(poly_fine, 0.5 * poly_coarse);
  // The STP-BV gradient is Lipschitz: 100 times smaller steps give (about) 100 times smaller jumps.
  EXPECT_LT(stp_fine, 0.05 * stp_coarse);
  EXPECT_LT(stp_fine, 1e-3);
}

}  // namespace
}  // namespace clearance
