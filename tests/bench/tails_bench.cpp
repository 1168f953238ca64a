// Bounded query tails on large bodies (issue 8): one pair of STP-BVs built from float32 point sets
// of 500, 2000 and 5000 hull vertices (ellipsoids, as a scanned link's hull), unsimplified, along a
// smooth relative trajectory that dwells in every regime: separated, overlapping (the cores apart,
// the margins overlapping: the 2r shell) and deep (the cores overlapping, EPA). Per status it
// prints the median, p99 and max of single-query times, the p99.9 of all queries, FCL's GJK/EPA
// (libccd) on the two hulls at the same poses in the same run, and the largest difference between
// our depth and an uncapped run's (GJK and EPA iteration caps at their largest) at every deep pose.
// Then the synthetic 30-link humanoid (tests/common/synthetic_humanoid.hpp: float32 STL links of
// 2-5k triangles): the seconds to build its bodies and its automatic pair set, and one proximity
// cycle (distances and gradients) over the automatic pairs and over every candidate pair, timed
// along a joint path within the limits (at most 1 rad/s per joint at 200 Hz).
// The pairs and the humanoid's cycles are measured pinned to each CPU the process may use, in
// turn, the pairs with the cost of a dependent load through 4 and 16 MB on that CPU: on a VM the
// vCPUs' shares of the last-level cache can differ (another tenant on the same cache), and the
// tails follow them (run under `taskset -c N` to measure one CPU only). Prints figures; never
// pass/fail.
//
// The trajectory (in a's frame, 200 Hz-like): b's orientation turns about a slowly turning axis
// by 0.01 rad per query; b's centre moves along a slowly turning direction u, and along u a
// feedback on the last signed distance follows a triangle wave between −kDeepest and +kFarthest,
// each query moving b by at most kMaxStep. The shares of the three regimes are printed.

#include <fcl/fcl.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <vector>

#include <sched.h>

#include "clearance/config/deployment.hpp"
#include "clearance/geometry/convex_hull.hpp"
#include "clearance/geometry/distance.hpp"
#include "clearance/geometry/stpbv_builder.hpp"
#include "clearance/model/kinematics.hpp"
#include "clearance/proximity/proximity_setup.hpp"
#include "fcl_convex.hpp"
#include "shared_data.hpp"
#include "synthetic_humanoid.hpp"

namespace {

using namespace clearance;
using Clock = std::chrono::steady_clock;

constexpr double kSmallRadius = 0.005;  // r (m)
constexpr double kBigRadius = 1.0;      // R (m)
constexpr double kDeepest = 0.03;       // m, the deepest signed distance the path asks
constexpr double kFarthest = 0.05;      // m
constexpr int kWavePeriod = 800;        // queries per triangle-wave period
constexpr double kMaxStep = 0.002;      // m of translation per query
constexpr double kTurnStep = 0.01;      // rad of rotation per query
constexpr int kQueries = 40000;

float roundedToFloat(double x) {
  const volatile float stored = static_cast<float>(x);
  return stored;
}

/// `count` float32-rounded points spread evenly (a Fibonacci lattice) on an ellipsoid: all of
/// them are hull vertices.
std::vector<Eigen::Vector3d> ellipsoidPoints(int count, const Eigen::Vector3d& axes) {
  std::vector<Eigen::Vector3d> points;
  const double golden = 3.14159265358979323846 * (3.0 - std::sqrt(5.0));
  for (int i = 0; i < count; ++i) {
    const double z = 1.0 - 2.0 * (i + 0.5) / count;
    const double rho = std::sqrt(1.0 - z * z), a = golden * i;
    const Eigen::Vector3d p(axes.x() * rho * std::cos(a), axes.y() * rho * std::sin(a),
                            axes.z() * z);
    points.emplace_back(roundedToFloat(p.x()), roundedToFloat(p.y()), roundedToFloat(p.z()));
  }
  return points;
}

using bench::fclConvex;

enum Regime { kSeparated, kOverlapping, kDeep, kOther, kRegimes };
const char* kRegimeNames[] = {"separated", "overlapping", "deep", "capped/other"};

Regime regimeOf(geometry::DistanceStatus s) {
  switch (s) {
    case geometry::DistanceStatus::Separated:
      return kSeparated;
    case geometry::DistanceStatus::Overlapping:
      return kOverlapping;
    case geometry::DistanceStatus::DeepPenetration:
      return kDeep;
    default:
      return kOther;
  }
}

double percentile(std::vector<double> v, double p) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<std::size_t>(p * static_cast<double>(v.size())))];
}

struct Pose {
  Eigen::Isometry3d b = Eigen::Isometry3d::Identity();
};

/// The relative trajectory; the feedback reads the signed distance of the previous query.
class Trajectory {
 public:
  explicit Trajectory(unsigned seed) : engine_(seed) {
    rotation_.setIdentity();
    axis_ = Eigen::Vector3d(0.3, 1.0, 0.2).normalized();
    direction_ = Eigen::Vector3d(1.0, 0.4, 0.3).normalized();
  }
  Eigen::Isometry3d next(double last_distance) {
    std::normal_distribution<double> n(0.0, 1.0);
    // Slowly turning axis and direction (a random walk of 0.02 rad per query, renormalised).
    axis_ = (axis_ + 0.02 * Eigen::Vector3d(n(engine_), n(engine_), n(engine_))).normalized();
    direction_ =
        (direction_ + 0.004 * Eigen::Vector3d(n(engine_), n(engine_), n(engine_))).normalized();
    rotation_ = Eigen::AngleAxisd(kTurnStep, axis_) * rotation_;
    const int phase = step_++ % kWavePeriod;
    const double w =
        phase < kWavePeriod / 2 ? 2.0 * phase / kWavePeriod : 2.0 - 2.0 * phase / kWavePeriod;
    const double wanted = -kDeepest + w * (kDeepest + kFarthest);
    reach_ += std::clamp(0.5 * (wanted - last_distance), -kMaxStep, kMaxStep);
    Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
    pose.linear() = rotation_;
    pose.translation() = reach_ * direction_;
    return pose;
  }

 private:
  std::mt19937 engine_;
  Eigen::Matrix3d rotation_;
  Eigen::Vector3d axis_, direction_;
  double reach_ = 0.4;
  int step_ = 0;
};

/// The bodies of one pair size, built once and measured on every CPU.
struct PairBodies {
  geometry::StpBv a, b;
  fcl::CollisionObjectd fa, fb;
};

/// Nanoseconds per dependent load through a random cycle over `bytes` of memory: the cost of a
/// walk step that misses, for the working set of a pair (two 5000-vertex bodies hold ~16 MB of
/// patches and limits). On a VM the share of the last-level cache a vCPU gets can differ from
/// one vCPU to the other (another tenant on the same cache), and the query tails follow it.
double dependentLoadNs(std::size_t bytes) {
  const std::size_t n = bytes / sizeof(std::size_t);
  std::vector<std::size_t> order(n), next(n);
  for (std::size_t i = 0; i < n; ++i)
    order[i] = i;
  std::shuffle(order.begin(), order.end(), std::mt19937_64(1u));
  for (std::size_t i = 0; i < n; ++i)
    next[order[i]] = order[(i + 1) % n];
  std::size_t j = 0;
  for (std::size_t k = 0; k < n; ++k)  // one lap warms what fits
    j = next[j];
  constexpr int kLoads = 4000000;
  const auto s = Clock::now();
  for (int k = 0; k < kLoads; ++k)
    j = next[j];
  const double ns = std::chrono::duration<double, std::nano>(Clock::now() - s).count() / kLoads;
  volatile std::size_t sink = j;
  (void)sink;
  return ns;
}

/// The CPUs this process may run on; the pair is measured pinned to each in turn.
std::vector<int> allowedCpus() {
  std::vector<int> cpus;
  cpu_set_t set;
  CPU_ZERO(&set);
  if (sched_getaffinity(0, sizeof(set), &set) == 0)
    for (int c = 0; c < CPU_SETSIZE; ++c)
      if (CPU_ISSET(c, &set)) cpus.push_back(c);
  return cpus;
}

bool pinTo(int cpu) {
  cpu_set_t set;
  CPU_ZERO(&set);
  CPU_SET(cpu, &set);
  return sched_setaffinity(0, sizeof(set), &set) == 0;
}

void pinToAll(const std::vector<int>& cpus) {
  cpu_set_t set;
  CPU_ZERO(&set);
  for (int cpu : cpus)
    CPU_SET(cpu, &set);
  sched_setaffinity(0, sizeof(set), &set);
}

void measure(const PairBodies& bodies, int vertices, int cpu) {
  const geometry::StpBv& a = bodies.a;
  const geometry::StpBv& b = bodies.b;
  fcl::CollisionObjectd fa = bodies.fa;
  fcl::CollisionObjectd fb = bodies.fb;
  fcl::DistanceRequestd request(true);
  request.enable_signed_distance = true;
  request.gjk_solver_type = fcl::GST_LIBCCD;

  geometry::DistanceSettings uncapped;
  uncapped.max_iterations = 100000;
  uncapped.epa_max_iterations = geometry::kEpaMaxVertices - 4;

  std::vector<double> ours[kRegimes], theirs[kRegimes], all;
  int count[kRegimes] = {};
  long iterations[kRegimes] = {};
  int most_iterations[kRegimes] = {};
  double worst_depth_error = 0.0;
  int uncapped_capped = 0;
  geometry::DistanceCache cache, cache_uncapped;
  Trajectory path(7u + static_cast<unsigned>(vertices));
  const Eigen::Isometry3d identity = Eigen::Isometry3d::Identity();
  double last = kFarthest;
  for (int q = 0; q < kQueries; ++q) {
    const Eigen::Isometry3d pose = path.next(last);
    const auto s = Clock::now();
    const geometry::DistanceResult r = geometry::computeDistance(a, identity, b, pose, cache);
    const double us = std::chrono::duration<double, std::micro>(Clock::now() - s).count();
    last = r.distance;
    const Regime g = regimeOf(r.status);
    ++count[g];
    iterations[g] += r.iterations;
    most_iterations[g] = std::max(most_iterations[g], r.iterations);
    ours[g].push_back(us);
    all.push_back(us);
    if (r.status == geometry::DistanceStatus::DeepPenetration ||
        r.status == geometry::DistanceStatus::EpaCapReached) {
      const auto u = geometry::computeDistance(a, identity, b, pose, cache_uncapped, uncapped);
      if (u.status != geometry::DistanceStatus::DeepPenetration) ++uncapped_capped;
      worst_depth_error = std::max(worst_depth_error, std::abs(u.distance - r.distance));
    } else {
      cache_uncapped = cache;
    }
    fb.setTransform(fcl::Transform3d(pose.matrix()));
    fcl::DistanceResultd fr;
    const auto fs = Clock::now();
    fcl::distance(&fa, &fb, request, fr);
    theirs[g].push_back(std::chrono::duration<double, std::micro>(Clock::now() - fs).count());
  }
  std::printf("  on CPU %d (dependent load through 4 MB %.0f ns, 16 MB %.0f ns):\n", cpu,
              dependentLoadNs(4u << 20), dependentLoadNs(16u << 20));
  std::printf("  %-13s %6s %7s %11s | %9s %9s %9s | %9s %9s %9s\n", "status", "share", "queries",
              "iter mean/max", "median us", "p99 us", "max us", "FCL med", "FCL p99", "FCL max");
  for (int g = 0; g < kRegimes; ++g) {
    if (count[g] == 0) continue;
    std::vector<double> sorted = ours[g];
    std::sort(sorted.begin(), sorted.end());
    std::printf("  %-13s %5.1f%% %7d %6.1f/%4d | %9.2f %9.2f %9.1f | %9.2f %9.2f %9.1f\n",
                kRegimeNames[g], 100.0 * count[g] / kQueries, count[g],
                static_cast<double>(iterations[g]) / count[g], most_iterations[g],
                percentile(ours[g], 0.5), percentile(ours[g], 0.99), sorted.back(),
                percentile(theirs[g], 0.5), percentile(theirs[g], 0.99),
                *std::max_element(theirs[g].begin(), theirs[g].end()));
  }
  std::printf("  all queries: p99.9 %.2f us, max %.1f us\n", percentile(all, 0.999),
              *std::max_element(all.begin(), all.end()));
  std::printf("  deep poses: largest |depth - uncapped depth| %.2e m (%d uncapped runs capped)\n",
              worst_depth_error, uncapped_capped);
}

void run(int vertices, const std::vector<int>& cpus) {
  const auto pa = ellipsoidPoints(vertices, Eigen::Vector3d(0.12, 0.08, 0.06));
  const auto pb = ellipsoidPoints(vertices, Eigen::Vector3d(0.10, 0.07, 0.05));
  geometry::StpBvOptions options;
  options.r = kSmallRadius;
  options.R = kBigRadius;
  const auto t0 = Clock::now();
  geometry::StpBv a = geometry::buildStpBv(pa, options);
  geometry::StpBv b = geometry::buildStpBv(pb, options);
  const double build_s = std::chrono::duration<double>(Clock::now() - t0).count() / 2.0;
  const auto hull_a = geometry::computeConvexHull(pa), hull_b = geometry::computeConvexHull(pb);
  const PairBodies bodies{std::move(a), std::move(b),
                          fcl::CollisionObjectd(fclConvex(hull_a), fcl::Transform3d::Identity()),
                          fcl::CollisionObjectd(fclConvex(hull_b), fcl::Transform3d::Identity())};
  std::printf("\n%d hull vertices per body: %zu patches (a), build %.2f s per body\n", vertices,
              static_cast<std::size_t>(bodies.a.patchCount()), build_s);
  for (int cpu : cpus) {
    if (!pinTo(cpu)) {
      std::printf("  CPU %d: could not pin the process there\n", cpu);
      continue;
    }
    measure(bodies, vertices, cpu);
  }
  pinToAll(cpus);
}

/// A joint path within the limits, at most 1 rad/s per joint, sampled at 200 Hz.
std::vector<Eigen::VectorXd> jointPath(const model::Model& m, const Eigen::VectorXd& q0, int n) {
  std::vector<Eigen::VectorXd> out;
  for (int k = 0; k < n; ++k) {
    Eigen::VectorXd q = q0;
    for (const auto& j : m.joints) {
      if (j.q_index < 0 || j.type == model::JointType::Floating) continue;
      const double mid = 0.5 * (j.lower + j.upper), amp = 0.45 * (j.upper - j.lower);
      const double omega = std::min(1.0 / std::max(amp, 1e-6), 2.0);
      q[j.q_index] = mid + amp * std::sin(omega * k * 0.005 + j.q_index);
    }
    out.push_back(q);
  }
  return out;
}

void runSyntheticHumanoid(const std::vector<int>& cpus) {
  const std::string dir = clearance::testing::makeTempDir("tails_bench_humanoid");
  const auto robot = clearance::testing::writeSyntheticHumanoid(dir);
  int least = 1 << 30, most = 0;
  for (int t : robot.triangles) {
    least = std::min(least, t);
    most = std::max(most, t);
  }
  std::printf("\nSynthetic humanoid: %zu links of %d-%d triangles (float32 STL)\n",
              robot.links.size(), least, most);
  for (const std::string mode : {"automatic", "all"}) {
    const auto t0 = Clock::now();
    const auto setup = proximity::buildProximitySetup(config::loadDeploymentConfig(
        clearance::testing::writeSyntheticHumanoidDeployment(dir, robot, mode, dir + "/cache")));
    const double total = std::chrono::duration<double>(Clock::now() - t0).count();
    const auto& m = setup.robot.model;
    int hull_vertices = 0;
    for (const auto& body : setup.proximity->bodies())
      hull_vertices = std::max(hull_vertices, body.volume->smallSphereCount());
    std::printf(
        "  pairs %-9s %4zu pairs; setup %.1f s (bodies: %d built in %.1f s, %d from the "
        "cache; largest %d ball-hull vertices)\n",
        mode.c_str(), setup.proximity->pairs().pairs.size(), total, setup.build_stats.built,
        setup.build_stats.seconds, setup.build_stats.from_cache, hull_vertices);
    const auto path = jointPath(m, setup.referenceConfiguration(), 2000);
    model::Data kinematics(m);
    proximity::ProximityData data(*setup.proximity);
    for (int cpu : cpus) {
      if (!pinTo(cpu)) {
        std::printf("    CPU %d: could not pin the process there\n", cpu);
        continue;
      }
      std::vector<double> times;
      double exact = 0;
      for (int round = 0; round < 2; ++round) {  // the first round warms the caches
        for (const auto& q : path) {
          model::forwardKinematics(m, kinematics, q);
          const auto s = Clock::now();
          proximity::computeProximity(*setup.proximity, m, kinematics, *setup.obstacles, data);
          if (round == 1) {
            times.push_back(std::chrono::duration<double, std::micro>(Clock::now() - s).count());
            exact += data.exact_queries;
          }
        }
      }
      std::printf(
          "    cycle on CPU %d: median %.1f us, p99 %.1f us, max %.1f us; %.1f exact queries a "
          "cycle\n",
          cpu, percentile(times, 0.5), percentile(times, 0.99),
          *std::max_element(times.begin(), times.end()), exact / times.size());
    }
    pinToAll(cpus);
  }
}

}  // namespace

// Usage: clearance_tails_bench [VERTICES...] (default 500 2000 5000, then the synthetic humanoid;
// with arguments, only those pair sizes).
int main(int argc, char** argv) {
  std::printf(
      "Bounded tails (issue 8): STP-BV r = %.3f m, R = %.1f m, float32 ellipsoid hulls;\n"
      "path: %.3f rad and at most %.3f m per query, signed distance swept between -%.2f\n"
      "and +%.2f m every %d queries; FCL = fcl::distance (libccd, signed) on the hulls.\n",
      kSmallRadius, kBigRadius, kTurnStep, kMaxStep, kDeepest, kFarthest, kWavePeriod);
  const std::vector<int> cpus = allowedCpus();
  if (argc > 1) {
    for (int i = 1; i < argc; ++i)
      run(std::atoi(argv[i]), cpus);
    return 0;
  }
  for (int vertices : {500, 2000, 5000})
    run(vertices, cpus);
  runSyntheticHumanoid(cpus);
  return 0;
}
