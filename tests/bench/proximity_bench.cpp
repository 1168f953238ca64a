// Proximity benchmarks (issue 3), side by side with FCL's GJK (libccd) on the same convex hulls:
//  - one JVRC-1 pair along a trajectory as a 200 Hz cycle sees it (the relative pose moves up to
//    about 5 mm and 0.015 rad per query), warm-started;
//  - the same pair at random poses (no coherence);
//  - a whole JVRC-1 cycle with gradients along a joint path within the limits (up to 1 rad/s at
//    200 Hz), for the paper-like pair set and for all candidate pairs, with the counts of exact
//    and culled pairs.
// Prints figures; never pass/fail.

#include <benchmark/benchmark.h>

#include <fcl/fcl.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <iostream>
#include <iterator>
#include <map>
#include <random>

#include "clearance/geometry/convex_hull.hpp"
#include "clearance/geometry/distance.hpp"
#include "clearance/geometry/sch_io.hpp"
#include "clearance/geometry/stpbv_builder.hpp"
#include "clearance/model/kinematics.hpp"
#include "clearance/proximity/proximity_setup.hpp"
#include "fcl_convex.hpp"
#include "shared_data.hpp"

namespace {

using namespace clearance;

struct PairFixture {
  std::shared_ptr<geometry::StpBv> stp_a, stp_b;
  std::shared_ptr<fcl::CollisionGeometryd> fcl_a, fcl_b;
  bool ok = false;
};

using bench::fclConvex;

/// The pairs measured: the paper's distance-control pair (head and right gripper, Fig. 3-4),
/// the right hand against the chest, and the left forearm against the left thigh (Fig. 6).
/// STP-BVs with r = 5 mm, R = 1 m and FCL convexes of the same hulls.
struct PairSpec {
  const char* a;
  const char* b;
  double offset;  ///< centre distance keeping the pair apart along the whole path (m)
};
constexpr PairSpec kPairs[] = {{"NECK_P_S", "R_WRIST_Y_S", 0.35},
                               {"R_WRIST_Y_S", "WAIST_R_S", 0.60},
                               {"L_ELBOW_P_S", "L_HIP_Y_S", 0.45}};

const PairFixture& pairFixture(int index) {
  static PairFixture fixtures[std::size(kPairs)];
  static bool built[std::size(kPairs)] = {};
  PairFixture& p = fixtures[index];
  if (built[index]) return p;
  built[index] = true;
  const auto a =
      testing::sharedFile(std::string("models/jvrc1/convex/jvrc1/") + kPairs[index].a + "-ch.txt");
  const auto b =
      testing::sharedFile(std::string("models/jvrc1/convex/jvrc1/") + kPairs[index].b + "-ch.txt");
  if (!a || !b) return p;
  geometry::StpBvOptions options;
  options.r = 0.005;
  options.R = 1.0;
  const auto pa = geometry::readPolyhedronPoints(*a);
  const auto pb = geometry::readPolyhedronPoints(*b);
  p.stp_a = std::make_shared<geometry::StpBv>(geometry::buildStpBv(pa, options));
  p.stp_b = std::make_shared<geometry::StpBv>(geometry::buildStpBv(pb, options));
  p.fcl_a = fclConvex(geometry::computeConvexHull(pa));
  p.fcl_b = fclConvex(geometry::computeConvexHull(pb));
  p.ok = true;
  return p;
}

/// Relative poses of b in a's frame along a smooth path: per step at most ~5 mm and ~0.015 rad,
/// always separated (the chest link is 40 cm tall: its centre stays 55-65 cm away).
std::vector<Eigen::Isometry3d> trajectory(int n, double offset) {
  std::vector<Eigen::Isometry3d> out;
  for (int k = 0; k < n; ++k) {
    const double t = k * 0.005;  // 200 Hz
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.translation() = Eigen::Vector3d(offset + 0.05 * std::sin(2.0 * t), 0.1 * std::sin(3.1 * t),
                                      0.08 * std::cos(2.3 * t));
    T.linear() = (Eigen::AngleAxisd(1.5 * std::sin(1.3 * t), Eigen::Vector3d::UnitZ()) *
                  Eigen::AngleAxisd(1.2 * std::cos(1.7 * t), Eigen::Vector3d::UnitX()))
                     .toRotationMatrix();
    out.push_back(T);
  }
  return out;
}

std::vector<Eigen::Isometry3d> randomPoses(int n, double offset) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<Eigen::Isometry3d> out;
  for (int k = 0; k < n; ++k) {
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    Eigen::Vector3d dir(u(rng), u(rng), u(rng));
    T.translation() = (offset + 0.05 + 0.1 * u(rng)) * dir.normalized();
    T.linear() = Eigen::Quaterniond(Eigen::Vector4d(u(rng), u(rng), u(rng), u(rng)).normalized())
                     .toRotationMatrix();
    out.push_back(T);
  }
  return out;
}

/// Per-query timing: the median and 99th percentile of the single-query times (steady_clock
/// around each query; its ~20 ns cost is in both columns) go into the counters, next to the
/// benchmark's own mean.
class QueryTimes {
 public:
  explicit QueryTimes(size_t capacity) { times_.reserve(capacity); }
  template <class F>
  void time(F&& query) {
    const auto t0 = std::chrono::steady_clock::now();
    query();
    const auto t1 = std::chrono::steady_clock::now();
    if (times_.size() < times_.capacity())
      times_.push_back(std::chrono::duration<double, std::micro>(t1 - t0).count());
  }
  void report(benchmark::State& state) {
    if (times_.empty()) return;
    std::sort(times_.begin(), times_.end());
    state.counters["median_us"] = times_[times_.size() / 2];
    state.counters["p99_us"] = times_[times_.size() * 99 / 100];
  }

 private:
  std::vector<double> times_;
};

void runOurs(benchmark::State& state, const std::vector<Eigen::Isometry3d>& poses, bool warm,
             const geometry::DistanceSettings& settings = {}) {
  const auto& f = pairFixture(static_cast<int>(state.range(0)));
  state.SetLabel(std::string(kPairs[state.range(0)].a) + "/" + kPairs[state.range(0)].b);
  if (!f.ok) {
    state.SkipWithError("JVRC-1 hulls not found: set CLEARANCE_SHARED");
    return;
  }
  geometry::DistanceCache cache;
  const Eigen::Isometry3d I = Eigen::Isometry3d::Identity();
  size_t k = 0;
  double sum = 0;
  QueryTimes times(1 << 20);
  for (auto _ : state) {
    if (!warm) cache.reset();
    times.time([&] {
      const auto r = geometry::computeDistance(*f.stp_a, I, *f.stp_b, poses[k], cache, settings);
      benchmark::DoNotOptimize(sum += r.distance);
    });
    k = (k + 1) % poses.size();
  }
  times.report(state);
}

void runFcl(benchmark::State& state, const std::vector<Eigen::Isometry3d>& poses) {
  const auto& f = pairFixture(static_cast<int>(state.range(0)));
  state.SetLabel(std::string(kPairs[state.range(0)].a) + "/" + kPairs[state.range(0)].b);
  if (!f.ok) {
    state.SkipWithError("JVRC-1 hulls not found: set CLEARANCE_SHARED");
    return;
  }
  fcl::CollisionObjectd a(f.fcl_a, fcl::Transform3d::Identity());
  fcl::CollisionObjectd b(f.fcl_b, fcl::Transform3d::Identity());
  fcl::DistanceRequestd request(true);
  request.gjk_solver_type = fcl::GST_LIBCCD;
  size_t k = 0;
  double sum = 0;
  QueryTimes times(1 << 20);
  for (auto _ : state) {
    b.setTransform(poses[k]);
    times.time([&] {
      fcl::DistanceResultd result;
      fcl::distance(&a, &b, request, result);
      benchmark::DoNotOptimize(sum += result.min_distance);
    });
    k = (k + 1) % poses.size();
  }
  times.report(state);
}

/// FCL's libccd GJK stops at an absolute 1e-6 m; ours by default at a relative 1e-6 of the
/// distance (2e-7 m at 20 cm). This variant runs ours at FCL's tolerance.
geometry::DistanceSettings fclLikeTolerance() {
  geometry::DistanceSettings s;
  s.relative_tolerance = 0.0;
  s.absolute_tolerance = 1e-6;
  return s;
}

double offsetOf(const benchmark::State& s) {
  return kPairs[s.range(0)].offset;
}
void BM_PairTrajectory_Ours(benchmark::State& s) {
  runOurs(s, trajectory(4000, offsetOf(s)), true);
}
void BM_PairTrajectory_OursAtFclTolerance(benchmark::State& s) {
  runOurs(s, trajectory(4000, offsetOf(s)), true, fclLikeTolerance());
}
void BM_PairTrajectory_Fcl(benchmark::State& s) {
  runFcl(s, trajectory(4000, offsetOf(s)));
}
void BM_PairRandom_Ours(benchmark::State& s) {
  runOurs(s, randomPoses(4000, offsetOf(s)), false);
}
void BM_PairRandom_Fcl(benchmark::State& s) {
  runFcl(s, randomPoses(4000, offsetOf(s)));
}
BENCHMARK(BM_PairTrajectory_Ours)->DenseRange(0, 2);
BENCHMARK(BM_PairTrajectory_OursAtFclTolerance)->DenseRange(0, 2);
BENCHMARK(BM_PairTrajectory_Fcl)->DenseRange(0, 2);
BENCHMARK(BM_PairRandom_Ours)->DenseRange(0, 2);
BENCHMARK(BM_PairRandom_Fcl)->DenseRange(0, 2);

/// A joint path within the limits, at most 1 rad/s per joint, sampled at 200 Hz.
std::vector<Eigen::VectorXd> jointPath(const model::Model& m, int n) {
  std::vector<Eigen::VectorXd> out;
  const Eigen::VectorXd q0 = m.neutralConfiguration();
  for (int k = 0; k < n; ++k) {
    const double t = k * 0.005;
    Eigen::VectorXd q = q0;
    for (const auto& j : m.joints) {
      if (j.q_index < 0 || j.type == model::JointType::Floating) continue;
      const double lo = std::isfinite(j.lower) ? j.lower : -M_PI,
                   hi = std::isfinite(j.upper) ? j.upper : M_PI;
      const double mid = 0.5 * (lo + hi), amp = 0.45 * (hi - lo);
      const double omega = std::min(1.0 / std::max(amp, 1e-6), 2.0);  // amp * omega <= 1 rad/s
      q[j.q_index] = mid + amp * std::sin(omega * t + j.q_index);
    }
    out.push_back(q);
  }
  return out;
}

void runCycle(benchmark::State& state, const std::string& deployment) {
  if (!testing::sharedFile("models/jvrc1")) {
    state.SkipWithError("JVRC-1 not found: set CLEARANCE_SHARED");
    return;
  }
  const auto setup = proximity::buildProximitySetup(clearance::config::loadDeploymentConfig(
      testing::sourceDir() + "/config/deployments/" + deployment));
  const auto& m = setup.robot.model;
  const auto path = jointPath(m, 2000);
  model::Data kin(m);
  proximity::ProximityData data(*setup.proximity);
  size_t k = 0;
  double exact = 0, culled = 0, cycles = 0;
  for (auto _ : state) {
    model::forwardKinematics(m, kin, path[k]);
    proximity::computeProximity(*setup.proximity, m, kin, *setup.obstacles, data);
    exact += data.exact_queries;
    culled += data.culled_pairs;
    cycles += 1;
    k = (k + 1) % path.size();
  }
  state.counters["pairs"] = static_cast<double>(data.self_pairs.size() + data.obstacle_pair_count);
  state.counters["exact"] = exact / cycles;
  state.counters["culled"] = culled / cycles;
}

void BM_JvrcCycle_PaperPairs(benchmark::State& s) {
  runCycle(s, "jvrc1.yaml");
}
void BM_JvrcCycle_AllPairs(benchmark::State& s) {
  runCycle(s, "jvrc1-all.yaml");
}
BENCHMARK(BM_JvrcCycle_PaperPairs)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_JvrcCycle_AllPairs)->Unit(benchmark::kMicrosecond);

/// Keeps every run's counters and times, for the closing summary.
class SummaryReporter : public benchmark::ConsoleReporter {
 public:
  void ReportRuns(const std::vector<Run>& runs) override {
    for (const Run& r : runs) {
      Entry& e = entries[r.benchmark_name()];
      for (const auto& [name, counter] : r.counters)
        e.counters[name] = counter.value;
      e.mean_us = r.GetAdjustedRealTime() * 1e6 / benchmark::GetTimeUnitMultiplier(r.time_unit);
    }
    ConsoleReporter::ReportRuns(runs);
  }
  struct Entry {
    std::map<std::string, double> counters;
    double mean_us = 0.0;
  };
  std::map<std::string, Entry> entries;
};

}  // namespace

// The closing summary: ours against FCL per pair (median of single queries, and the mean), and
// the cycle times, each against the targets on this machine.
int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  SummaryReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  benchmark::Shutdown();

  auto entry = [&](const std::string& name) -> const SummaryReporter::Entry* {
    auto it = reporter.entries.find(name);
    return it == reporter.entries.end() ? nullptr : &it->second;
  };
  std::printf(
      "\nsummary (targets: trajectory median <= 0.6 us and >= 3x FCL; cycles <= 50 / 200 us)\n");
  for (int i = 0; i < static_cast<int>(std::size(kPairs)); ++i) {
    for (const char* kind : {"Trajectory", "Random"}) {
      const auto* ours = entry(std::string("BM_Pair") + kind + "_Ours/" + std::to_string(i));
      const auto* fcl = entry(std::string("BM_Pair") + kind + "_Fcl/" + std::to_string(i));
      if (!ours || !fcl || !ours->counters.count("median_us") || !fcl->counters.count("median_us"))
        continue;
      const double o = ours->counters.at("median_us"), f = fcl->counters.at("median_us");
      const bool judged = std::string(kind) == "Trajectory";
      std::printf(
          "  %-26s %-10s ours %6.3f us (mean %6.3f)  FCL %6.3f us (mean %6.3f)  %4.1fx (mean "
          "%4.1fx)%s\n",
          (std::string(kPairs[i].a) + "/" + kPairs[i].b).c_str(), kind, o, ours->mean_us, f,
          fcl->mean_us, f / o, fcl->mean_us / ours->mean_us,
          judged ? (o <= 0.6 && f / o >= 3.0 ? "  met" : "  NOT met") : "");
    }
  }
  for (const auto& [name, target] :
       {std::pair<std::string, double>{"BM_JvrcCycle_PaperPairs", 50.0},
        std::pair<std::string, double>{"BM_JvrcCycle_AllPairs", 200.0}}) {
    const auto* e = entry(name);
    if (!e) continue;
    std::printf(
        "  %-37s %7.1f us per cycle, %5.1f exact and %5.1f culled pairs  (target %.0f us)%s\n",
        name.c_str(), e->mean_us, e->counters.count("exact") ? e->counters.at("exact") : 0.0,
        e->counters.count("culled") ? e->counters.at("culled") : 0.0, target,
        e->mean_us <= target ? "  met" : "  NOT met");
  }
  return 0;
}
