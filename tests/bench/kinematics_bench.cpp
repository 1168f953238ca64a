// Forward kinematics and Jacobians, ours against Orocos KDL, on JVRC-1 (the default humanoid
// when ../shared is absent), fixed and floating base, at 256 random configurations cycled
// through:
//   BM_Fk/<impl>/<base>           every link pose
//   BM_FkJacobians/<impl>/<base>  every link pose plus the 6 x nv Jacobian of every body (the
//                                 links with collision geometry)
// KDL: TreeFkSolverPos_recursive::JntToCart per link, TreeJntToJacSolver::JntToJac per body.
// KDL has no floating base: its floating variants compose the base pose themselves, one frame
// product per link pose and one rotation of each Jacobian (KDL::changeBase); the base's own six
// columns are not filled in for KDL, which favours KDL slightly.
// The closing note prints the medians side by side and our speed-up over KDL.

#include <benchmark/benchmark.h>

#include <Eigen/Geometry>
#include <cstdio>
#include <fstream>
#include <map>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "clearance/model/kinematics.hpp"
#include "clearance/model/urdf_loader.hpp"
#include "kdl_oracle.hpp"
#include "robots.hpp"

namespace {

using clearance::model::Data;
using clearance::model::Model;

constexpr int kConfigurations = 256;

std::string readFile(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

/// One robot, fixed or floating base, with both implementations' inputs precomputed.
struct Setup {
  clearance::model::RobotDescription robot;
  bool floating = false;
  std::vector<Eigen::VectorXd> qs;  // ours
  // KDL
  KDL::Tree tree;
  std::vector<KDL::JntArray> qks;
  std::vector<KDL::Frame> bases;   // the free-flyer's pose per configuration (identity if fixed)
  std::vector<std::string> links;  // links KDL knows (every link but none on these models)
  std::vector<int> body_links;     // our link indices of the bodies
  std::vector<std::string> body_names;
};

std::unique_ptr<Setup> makeSetup(const clearance::testing::TestRobot& robot, bool floating) {
  auto s = std::make_unique<Setup>();
  s->floating = floating;
  clearance::model::LoadOptions options;
  if (!robot.package_name.empty()) options.package_paths.add(robot.package_name, robot.package_dir);
  options.floating_base = floating;
  options.load_geometry = true;  // for the bodies
  s->robot = clearance::model::loadUrdf(robot.urdf, options);
  const Model& m = s->robot.model;

  const std::string xml = readFile(robot.urdf);
  const urdf::ModelInterfaceSharedPtr u = urdf::parseURDF(xml);
  if (!u || !kdl_parser::treeFromUrdfModel(*u, s->tree))
    throw std::runtime_error("KDL could not load " + robot.urdf);
  const clearance::testing::KdlOracle oracle(xml, m);  // maps our q onto KDL's joint array

  Data data(m);
  for (int k = 0; k < kConfigurations; ++k) {
    const Eigen::VectorXd q = clearance::model::randomConfiguration(m, 5000 + k);
    s->qs.push_back(q);
    clearance::model::forwardKinematics(m, data, q);
    s->qks.push_back(oracle.toKdl(data));
    KDL::Frame base = KDL::Frame::Identity();
    if (floating) {
      base.p = KDL::Vector(q[0], q[1], q[2]);
      base.M = KDL::Rotation::Quaternion(q[3], q[4], q[5], q[6]);
    }
    s->bases.push_back(base);
  }
  for (const auto& l : m.links)
    if (oracle.hasSegment(l.name)) s->links.push_back(l.name);
  for (const auto& b : s->robot.bodies) {
    s->body_links.push_back(b.link_index);
    s->body_names.push_back(b.link);
  }
  return s;
}

void oursFk(benchmark::State& state, const Setup* s) {
  const Model& m = s->robot.model;
  Data data(m);
  size_t k = 0;
  for (auto _ : state) {
    clearance::model::forwardKinematics(m, data, s->qs[k]);
    benchmark::DoNotOptimize(data.link_position.data());
    benchmark::DoNotOptimize(data.link_rotation.data());
    benchmark::ClobberMemory();
    k = (k + 1) % s->qs.size();
  }
  state.counters["links"] = m.nlinks();
}

void kdlFk(benchmark::State& state, const Setup* s) {
  KDL::TreeFkSolverPos_recursive solver(s->tree);
  std::vector<KDL::Frame> frames(s->links.size());
  size_t k = 0;
  for (auto _ : state) {
    const KDL::JntArray& qk = s->qks[k];
    for (size_t l = 0; l < s->links.size(); ++l) {
      solver.JntToCart(qk, frames[l], s->links[l]);
      if (s->floating) frames[l] = s->bases[k] * frames[l];
    }
    benchmark::DoNotOptimize(frames.data());
    benchmark::ClobberMemory();
    k = (k + 1) % s->qks.size();
  }
  state.counters["links"] = static_cast<double>(s->links.size());
}

void oursFkJacobians(benchmark::State& state, const Setup* s) {
  const Model& m = s->robot.model;
  Data data(m);
  std::vector<Eigen::MatrixXd> jacobians(s->body_links.size(), Eigen::MatrixXd::Zero(6, m.nv));
  size_t k = 0;
  for (auto _ : state) {
    clearance::model::forwardKinematics(m, data, s->qs[k]);
    for (size_t b = 0; b < s->body_links.size(); ++b)
      clearance::model::linkJacobian(m, data, s->body_links[b], jacobians[b]);
    benchmark::DoNotOptimize(data.link_position.data());
    benchmark::DoNotOptimize(jacobians.data());
    benchmark::ClobberMemory();
    k = (k + 1) % s->qs.size();
  }
  state.counters["links"] = m.nlinks();
  state.counters["bodies"] = static_cast<double>(s->body_links.size());
}

void kdlFkJacobians(benchmark::State& state, const Setup* s) {
  KDL::TreeFkSolverPos_recursive fk(s->tree);
  KDL::TreeJntToJacSolver jac(s->tree);
  const unsigned nj = s->tree.getNrOfJoints();
  std::vector<KDL::Frame> frames(s->links.size());
  std::vector<KDL::Jacobian> jacobians(s->body_names.size(), KDL::Jacobian(nj));
  KDL::Jacobian scratch(nj);
  size_t k = 0;
  for (auto _ : state) {
    const KDL::JntArray& qk = s->qks[k];
    for (size_t l = 0; l < s->links.size(); ++l) {
      fk.JntToCart(qk, frames[l], s->links[l]);
      if (s->floating) frames[l] = s->bases[k] * frames[l];
    }
    for (size_t b = 0; b < s->body_names.size(); ++b) {
      if (s->floating) {
        jac.JntToJac(qk, scratch, s->body_names[b]);
        KDL::changeBase(scratch, s->bases[k].M, jacobians[b]);
      } else {
        jac.JntToJac(qk, jacobians[b], s->body_names[b]);
      }
    }
    benchmark::DoNotOptimize(frames.data());
    benchmark::DoNotOptimize(jacobians.data());
    benchmark::ClobberMemory();
    k = (k + 1) % s->qks.size();
  }
  state.counters["links"] = static_cast<double>(s->links.size());
  state.counters["bodies"] = static_cast<double>(s->body_names.size());
}

/// Console output as usual, and the medians (real and CPU time, us) kept for the closing note.
class MedianReporter : public benchmark::ConsoleReporter {
 public:
  void ReportRuns(const std::vector<Run>& runs) override {
    for (const Run& r : runs) {
      if (r.run_type != Run::RT_Aggregate || r.aggregate_name != "median") continue;
      const double to_us = 1e6 / benchmark::GetTimeUnitMultiplier(r.time_unit);
      real_us[r.run_name.function_name] = r.GetAdjustedRealTime() * to_us;
      cpu_us[r.run_name.function_name] = r.GetAdjustedCPUTime() * to_us;
    }
    ConsoleReporter::ReportRuns(runs);
  }
  std::map<std::string, double> real_us, cpu_us;
};

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;

  std::optional<clearance::testing::TestRobot> robot = clearance::testing::sharedRobot("jvrc1");
  if (!robot) {
    std::printf(
        "NOTE: JVRC-1 not found (set CLEARANCE_SHARED to the shared/ folder); benchmarking the "
        "default humanoid instead.\n");
    robot = clearance::testing::defaultHumanoid();
  }
  const std::unique_ptr<Setup> fixed = makeSetup(*robot, false);
  const std::unique_ptr<Setup> floating = makeSetup(*robot, true);
  std::printf("robot %s: %d links, nv %d (fixed) / %d (floating), %zu bodies, %d configurations\n",
              robot->name.c_str(), fixed->robot.model.nlinks(), fixed->robot.model.nv,
              floating->robot.model.nv, fixed->body_links.size(), kConfigurations);

  struct Case {
    const char* name;
    void (*fn)(benchmark::State&, const Setup*);
    const Setup* setup;
  };
  const Case cases[] = {
      {"BM_Fk/ours/fixed", oursFk, fixed.get()},
      {"BM_Fk/kdl/fixed", kdlFk, fixed.get()},
      {"BM_Fk/ours/floating", oursFk, floating.get()},
      {"BM_Fk/kdl/floating", kdlFk, floating.get()},
      {"BM_FkJacobians/ours/fixed", oursFkJacobians, fixed.get()},
      {"BM_FkJacobians/kdl/fixed", kdlFkJacobians, fixed.get()},
      {"BM_FkJacobians/ours/floating", oursFkJacobians, floating.get()},
      {"BM_FkJacobians/kdl/floating", kdlFkJacobians, floating.get()},
  };
  for (const Case& c : cases)
    benchmark::RegisterBenchmark(c.name, c.fn, c.setup)
        ->Unit(benchmark::kMicrosecond)
        ->MinTime(0.2)
        ->Repetitions(9)
        ->ReportAggregatesOnly(true);

  MedianReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  benchmark::Shutdown();

  // Closing note: medians side by side and the ratios (aim: ours at least 10x faster). CPU time
  // is shown too: on a loaded machine it is the steadier of the two.
  std::printf("\nmedians of 9 repetitions (%s), us per call (real time; CPU time in brackets):\n",
              robot->name.c_str());
  std::printf("  %-24s %20s %20s %17s\n", "", "ours", "KDL", "speed-up");
  bool all_met = true, any = false;
  for (const char* what : {"BM_Fk", "BM_FkJacobians"}) {
    for (const char* base : {"fixed", "floating"}) {
      const std::string ours = std::string(what) + "/ours/" + base;
      const std::string kdl = std::string(what) + "/kdl/" + base;
      if (!reporter.real_us.count(ours) || !reporter.real_us.count(kdl)) continue;
      any = true;
      const double ratio = reporter.real_us[kdl] / reporter.real_us[ours];
      const double cpu_ratio = reporter.cpu_us[kdl] / reporter.cpu_us[ours];
      all_met = all_met && ratio >= 10.0;
      std::printf("  %-24s %9.3f [%8.3f] %9.3f [%8.3f] %6.1fx [%6.1fx]%s\n",
                  (std::string(what) + "/" + base).c_str(), reporter.real_us[ours],
                  reporter.cpu_us[ours], reporter.real_us[kdl], reporter.cpu_us[kdl], ratio,
                  cpu_ratio, ratio >= 10.0 ? "" : "  below the 10x aim");
    }
  }
  if (any)
    std::printf("%s\n", all_met ? "aim met: ours is at least 10x faster than KDL in every case"
                                : "aim NOT met in every case: see the rows marked above");
  return 0;
}
