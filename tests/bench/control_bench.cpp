// clearance_control_bench: the solver time per control cycle on JVRC-1 with a floating base,
// 6 levels (feet, CoM, self-collision N_c = 5, gaze, gripper, posture) and the paper-like pairs
// (config/deployments/jvrc1.yaml), in a closed loop: the controller's command is integrated and
// proximity recomputed every cycle. Beside it, in the same run and on the same tasks, the naive
// reference: eq. 4-5 with Eigen's JacobiSVD pseudo-inverses, nothing reused. Prints medians, p99
// and the ratio. Not a ctest test: run it by hand (Release).

#include <Eigen/SVD>
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <iostream>
#include <vector>

#include "clearance/config/deployment.hpp"
#include "clearance/control/controller.hpp"
#include "clearance/control/tasks.hpp"
#include "clearance/model/kinematics.hpp"
#include "clearance/sequencer/system.hpp"
#include "shared_data.hpp"

namespace {

using namespace clearance;
using Clock = std::chrono::steady_clock;

double us(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double, std::micro>(b - a).count();
}

double percentile(std::vector<double> v, double p) {
  std::sort(v.begin(), v.end());
  return v[static_cast<std::size_t>(p * static_cast<double>(v.size() - 1))];
}

/// Eq. 4-5 as written, with a fresh JacobiSVD pseudo-inverse per level.
Eigen::VectorXd naiveSolve(const std::vector<Eigen::MatrixXd>& J,
                           const std::vector<Eigen::VectorXd>& r, int nv) {
  Eigen::VectorXd qdot = Eigen::VectorXd::Zero(nv);
  Eigen::MatrixXd P = Eigen::MatrixXd::Identity(nv, nv);
  for (std::size_t i = 0; i < J.size(); ++i) {
    const Eigen::MatrixXd A = J[i] * P;
    Eigen::JacobiSVD<Eigen::MatrixXd> svd(A, Eigen::ComputeThinU | Eigen::ComputeThinV);
    svd.setThreshold(1e-7);
    Eigen::VectorXd inv = svd.singularValues();
    for (Eigen::Index k = 0; k < inv.size(); ++k)
      inv[k] = inv[k] > 1e-7 * std::max(1.0, svd.singularValues()[0]) ? 1.0 / inv[k] : 0.0;
    const Eigen::MatrixXd pinv = svd.matrixV() * inv.asDiagonal() * svd.matrixU().transpose();
    qdot += pinv * (r[i] - J[i] * qdot);
    P -= pinv * A;
  }
  return qdot;
}

}  // namespace

int main() {
  if (!testing::sharedFile("models/jvrc1")) {
    std::cout << "clearance_control_bench: JVRC-1 not found; set CLEARANCE_SHARED\n";
    return 0;
  }
  const auto deployment =
      config::loadDeploymentConfig(testing::sourceDir() + "/config/deployments/jvrc1.yaml");
  const sequencer::System system(deployment);
  const model::Model& m = system.model();
  control::Controller controller(m, system.controller_settings, system.layout.capacity());
  model::Data kin(m);
  Eigen::VectorXd q = system.setup.referenceConfiguration();
  model::forwardKinematics(m, kin, q);

  // The 6 levels: feet, CoM, collision avoidance (N_c = 5 rows of eq. 18, or velocity dampers
  // for every pair closer than its activation with hqp), gaze, gripper, posture.
  const auto build = [&](control::Controller& c, bool hqp) {
    const auto frame = [&](const char* name, const char* role, control::AxisMask axes, int level) {
      auto task =
          std::make_unique<control::FrameTask>(name, m, system.resolveFrame(role), axes, 2.0);
      task->setTarget(kin.link_position[static_cast<std::size_t>(system.resolveFrame(role))],
                      kin.link_rotation[static_cast<std::size_t>(system.resolveFrame(role))]);
      c.push(std::move(task), level);
    };
    frame("left_foot", "left_foot", control::kAllAxes, 0);
    frame("right_foot", "right_foot", control::kAllAxes, 0);
    auto com = std::make_unique<control::CenterOfMassTask>(
        "com", m, std::array<bool, 3>{true, true, false}, 2.0);
    com->setTarget(model::centerOfMass(m, kin));
    c.push(std::move(com), 1);
    if (hqp) {
      control::VelocityDamperTask::Settings ds;
      ds.rows = deployment.control.damper_rows;
      ds.damping = deployment.control.damper_damping;
      ds.security = deployment.control.damper_security;
      ds.influence = deployment.control.damper_influence;
      c.push(std::make_unique<control::VelocityDamperTask>("collision", m.nv,
                                                           system.layout.capacity(), ds),
             2);
    } else {
      control::CollisionTask::Settings cs;
      cs.rows = 5;
      c.push(
          std::make_unique<control::CollisionTask>("collision", m.nv, system.layout.capacity(), cs),
          2);
    }
    auto gaze = std::make_unique<control::GazeTask>("gaze", m, system.resolveFrame("head"),
                                                    Eigen::Vector3d::UnitX(), 2.0);
    gaze->setTarget(kin.link_position[static_cast<std::size_t>(system.resolveFrame("head"))] +
                    Eigen::Vector3d(1.0, -0.3, -0.4));
    c.push(std::move(gaze), 3);
    const int gripper = system.resolveFrame("right_gripper");
    auto reach =
        std::make_unique<control::FrameTask>("gripper", m, gripper, control::kAllAxes, 1.0);
    reach->setTarget(
        kin.link_position[static_cast<std::size_t>(gripper)] + Eigen::Vector3d(0.25, 0.1, 0.25),
        kin.link_rotation[static_cast<std::size_t>(gripper)]);
    c.push(std::move(reach), 4);
    c.push(std::make_unique<control::PostureTask>("posture", m, std::vector<int>{}, 1.0, q), 5);
  };
  build(controller, false);
  const Eigen::VectorXd q_start = q;

  proximity::ProximityData data(*system.setup.proximity);
  sequencer::SampleBuffer buffer(system.layout);
  const double dt = system.controller_settings.dt;
  std::vector<double> ours, in_controller, step_total, naive;
  const auto& cs_ = system.controller_settings;
  control::LevelStack stack(cs_.max_levels, cs_.max_rows, m.nv);
  control::ProjectionSolver solver(cs_.max_rows, m.nv, cs_.damping);
  control::SolveReport report(cs_.max_levels);
  // The same solver with every level through its m x m Gram matrix (no null-space basis for the
  // last level), to show what the basis route saves.
  control::ProjectionSolver gram_only(cs_.max_rows, m.nv, cs_.damping);
  gram_only.setNullSpaceBasis(false);
  control::SolveReport gram_report(cs_.max_levels);
  Eigen::VectorXd gram_qdot(m.nv);
  std::vector<double> gram_times;
  Eigen::VectorXd ours_qdot(m.nv);
  double worst_difference = 0.0, worst_route = 0.0;
  const int cycles = 2000;
  for (int k = 0; k < cycles; ++k) {
    model::forwardKinematics(m, kin, q);
    proximity::computeProximity(*system.setup.proximity, m, kin, *system.setup.obstacles, data);
    const auto input = buffer.fill(data, static_cast<std::uint64_t>(k + 1), 0);
    control::StateInput state{static_cast<std::uint64_t>(k + 1), &q};
    const auto t0 = Clock::now();
    const Eigen::VectorXd command = controller.step(state, input);
    const auto t1 = Clock::now();
    in_controller.push_back(controller.report().solver_time_us);
    step_total.push_back(us(t0, t1));
    // The naive reference on the same task rows (levels grouped as the controller does).
    std::vector<Eigen::MatrixXd> J;
    std::vector<Eigen::VectorXd> r;
    for (int i = 0; i < controller.taskCount(); ++i) {
      const control::Task& t = controller.task(i);
      if (i == 0 || controller.taskLevel(i) != controller.taskLevel(i - 1)) {
        J.emplace_back(0, m.nv);
        r.emplace_back(0);
      }
      Eigen::MatrixXd Jn(J.back().rows() + t.rows(), m.nv);
      Jn << J.back(), t.jacobian();
      Eigen::VectorXd rn(r.back().size() + t.rows());
      rn << r.back(), t.reference();
      J.back() = Jn;
      r.back() = rn;
    }
    // Both solvers on the same rows (the references as the tasks give them, no blend terms).
    stack.count = static_cast<int>(J.size());
    for (std::size_t l = 0; l < J.size(); ++l) {
      auto& L = stack.levels[l];
      L.rows = static_cast<int>(J[l].rows());
      L.J.topRows(L.rows) = J[l];
      L.r.head(L.rows) = r[l];
    }
    const auto s0 = Clock::now();
    solver.solve(stack, ours_qdot, report);
    const auto s1 = Clock::now();
    const Eigen::VectorXd reference = naiveSolve(J, r, m.nv);
    const auto s2 = Clock::now();
    gram_only.solve(stack, gram_qdot, gram_report);
    gram_times.push_back(us(s2, Clock::now()));
    worst_route = std::max(worst_route, (gram_qdot - ours_qdot).lpNorm<Eigen::Infinity>());
    ours.push_back(us(s0, s1));
    naive.push_back(us(s1, s2));
    if (std::none_of(report.damped.begin(), report.damped.end(), [](bool d) { return d; }))
      worst_difference =
          std::max(worst_difference, (reference - ours_qdot).lpNorm<Eigen::Infinity>());
    model::integrate(m, q, command, dt, q);
  }
  const double med = percentile(ours, 0.5), p99 = percentile(ours, 0.99);
  const double nmed = percentile(naive, 0.5), np99 = percentile(naive, 0.99);
  std::printf("JVRC-1 floating base, nv = %d, 6 levels, %d pairs + ball, %d cycles\n", m.nv,
              system.layout.self_pairs, cycles);
  std::printf("  ours (projection, Gram eigen):   median %7.1f us   p99 %7.1f us\n", med, p99);
  std::printf(
      "  without the null-space basis:    median %7.1f us   p99 %7.1f us (same q̇ within %.1e)\n",
      percentile(gram_times, 0.5), percentile(gram_times, 0.99), worst_route);
  std::printf(
      "  in the controller: solves %.1f us median (two at a stack change), whole step %.1f us\n",
      percentile(in_controller, 0.5), percentile(step_total, 0.5));
  std::printf("  naive (JacobiSVD per level):     median %7.1f us   p99 %7.1f us\n", nmed, np99);
  std::printf(
      "  ratio naive / ours (median): %.2fx; worst |q̇ difference| when nothing is damped %.2e "
      "rad/s\n",
      nmed / med, worst_difference);
  std::printf("  targets: median <= 50 us %s, p99 <= 150 us %s, >= 3x naive %s\n",
              med <= 50 ? "met" : "NOT met", p99 <= 150 ? "met" : "NOT met",
              nmed / med >= 3 ? "met" : "NOT met");

  // The hierarchical QP on the same levels (dampers for the pairs, joint bounds on top), its
  // own closed loop from the same start, in the same run.
  control::ControllerSettings hs = system.controller_settings;
  hs.solver = control::SolverKind::Hqp;
  control::Controller hqp(m, hs, system.layout.capacity());
  q = q_start;
  model::forwardKinematics(m, kin, q);
  build(hqp, true);
  std::vector<double> hqp_times, hqp_iterations, hqp_active;
  long long caps = 0;
  int most_pairs = 0;
  auto* dampers = dynamic_cast<control::VelocityDamperTask*>(hqp.find("collision"));
  for (int k = 0; k < cycles; ++k) {
    model::forwardKinematics(m, kin, q);
    proximity::computeProximity(*system.setup.proximity, m, kin, *system.setup.obstacles, data);
    const auto input = buffer.fill(data, static_cast<std::uint64_t>(k + 1), 0);
    control::StateInput state{static_cast<std::uint64_t>(k + 1), &q};
    const Eigen::VectorXd command = hqp.step(state, input);
    hqp_times.push_back(hqp.report().solver_time_us);
    hqp_iterations.push_back(hqp.solveReport().iterations);
    hqp_active.push_back(hqp.solveReport().active);
    caps += hqp.solveReport().cap_reached ? 1 : 0;
    most_pairs = std::max(most_pairs, dampers->activePairs());
    model::integrate(m, q, command, dt, q);
  }
  const double hmed = percentile(hqp_times, 0.5), hp99 = percentile(hqp_times, 0.99);
  std::printf(
      "  hqp (dampers, joint bounds):     median %7.1f us   p99 %7.1f us (in the controller; "
      "projection there: %.1f / %.1f us)\n",
      hmed, hp99, percentile(in_controller, 0.5), percentile(in_controller, 0.99));
  std::printf(
      "  hqp active-set iterations median %.0f max %.0f, active inequalities median %.0f max %.0f, "
      "cap reached %lld\n",
      percentile(hqp_iterations, 0.5), percentile(hqp_iterations, 1.0), percentile(hqp_active, 0.5),
      percentile(hqp_active, 1.0), caps);
  std::printf(
      "  dampers: up to %d pairs within their influence distance, %lld cycle-pairs without a "
      "row (%d rows)\n",
      most_pairs, dampers->overflowTotal(), dampers->rows());
  std::printf("  hqp targets: median <= 100 us %s, p99 <= 300 us %s\n",
              hmed <= 100 ? "met" : "NOT met", hp99 <= 300 ? "met" : "NOT met");
  return 0;
}
