// The property sweep of issue 8: every body an STL exporter could hand us builds, with the
// guarantees of the volume. Families: tessellated cylinders, cones, spheres, capsules and torus
// sections (8-2000 segments), random rotations and offsets, scales 1 mm-1 m, coordinates rounded
// to float32 as STL stores them, some with duplicated and near-duplicated points. For each case:
//  - it builds (no exception, no fallback to a looser volume: the builder has none);
//  - every input point is inside, at depth >= r (h(v) >= h_points(v) + r in every direction);
//  - the bounds h <= h_hull + r' + sagitta + 2 ε hold (r' = r + ε, ε the reported perturbation);
//  - its support is within 1e-5 m of the STP-BV of the same shape in double precision, without
//    rounding or duplicates.
// StpBvSweep.BudgetedSubset runs 600 cases (up to 256 segments) in the default suite; the long
// sweep (StpBvSweep.DISABLED_Long, run by the CTest test StpBvSweep.LongRun: `ctest -L long`)
// runs CLEARANCE_SWEEP_CASES (default 10000) from seed CLEARANCE_SWEEP_FIRST_SEED (100000).

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <cstdlib>
#include <initializer_list>
#include <iostream>
#include <random>
#include <string>
#include <vector>

#include "clearance/geometry/stpbv_builder.hpp"
#include "support_checks.hpp"

namespace cg = clearance::geometry;
namespace ct = clearance::testing;

namespace {

constexpr double kPi = 3.14159265358979323846;

struct SweepCase {
  std::string what;
  std::vector<Eigen::Vector3d> exact;    ///< double precision, no duplicates
  std::vector<Eigen::Vector3d> rounded;  ///< as an STL file holds it
  double r = 0.005;
};

/// Unit-size shape of `family` with about `segments` segments, in its own frame.
std::vector<Eigen::Vector3d> unitShape(int family, int segments) {
  std::vector<Eigen::Vector3d> p;
  const int n = segments;
  const int m = std::max(3, static_cast<int>(std::sqrt(static_cast<double>(segments))));
  switch (family) {
    case 0:  // cylinder
      for (int ring = 0; ring < 2; ++ring)
        for (int k = 0; k < n; ++k) {
          const double a = 2 * kPi * k / n;
          p.emplace_back(std::cos(a), std::sin(a), ring ? 0.6 : -0.6);
        }
      break;
    case 1:  // cone
      for (int k = 0; k < n; ++k) {
        const double a = 2 * kPi * k / n;
        p.emplace_back(std::cos(a), std::sin(a), 0.0);
      }
      p.emplace_back(0.0, 0.0, 1.5);
      break;
    case 2:  // UV sphere
      for (int i = 1; i < m; ++i)
        for (int k = 0; k < 2 * m; ++k) {
          const double t = kPi * i / m, a = 2 * kPi * k / (2 * m);
          p.emplace_back(std::sin(t) * std::cos(a), std::sin(t) * std::sin(a), std::cos(t));
        }
      p.emplace_back(0.0, 0.0, 1.0);
      p.emplace_back(0.0, 0.0, -1.0);
      break;
    case 3:  // capsule
      for (int i = 0; i <= m; ++i)
        for (int k = 0; k < 2 * m; ++k) {
          const double t = kPi * i / m, a = 2 * kPi * k / (2 * m), z = std::cos(t);
          p.emplace_back(std::sin(t) * std::cos(a), std::sin(t) * std::sin(a),
                         z + (i <= m / 2 ? 0.8 : -0.8));
        }
      break;
    default:  // half a torus (major 2, minor 0.5): an elbow of a pipe
      for (int i = 0; i < m; ++i)
        for (int k = 0; k < m; ++k) {
          const double u = kPi * i / (m - 1), v = 2 * kPi * k / m;
          p.emplace_back((2 + 0.5 * std::cos(v)) * std::cos(u),
                         (2 + 0.5 * std::cos(v)) * std::sin(u), 0.5 * std::sin(v));
        }
      break;
  }
  return p;
}

double roundedToFloat(double x) {
  const volatile float stored = static_cast<float>(x);  // through memory: no folding
  return stored;
}

SweepCase makeCase(unsigned seed, int max_segments) {
  std::mt19937 engine(seed);
  std::uniform_int_distribution<int> family_of(0, 4);
  const int segment_choices[] = {8, 16, 33, 64, 128, 256, 720, 2000};
  int choices = 0;
  while (choices < 8 && segment_choices[choices] <= max_segments)
    ++choices;
  std::uniform_int_distribution<int> segments_of(0, choices - 1);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::normal_distribution<double> normal(0.0, 1.0);
  const int family = family_of(engine);
  const int segments = segment_choices[segments_of(engine)];
  const double scale = std::pow(10.0, -3.0 + 3.0 * unit(engine)) / 2.5;  // largest extent 1 mm-1 m
  const Eigen::Quaterniond rotation =
      Eigen::Quaterniond(normal(engine), normal(engine), normal(engine), normal(engine))
          .normalized();
  const Eigen::Vector3d offset(0.6 * unit(engine) - 0.3, 0.6 * unit(engine) - 0.3,
                               0.6 * unit(engine));
  SweepCase c;
  static const char* names[] = {"cylinder", "cone", "sphere", "capsule", "torus section"};
  c.what = std::string(names[family]) + " " + std::to_string(segments) + " segments, scale " +
           std::to_string(scale) + " m, seed " + std::to_string(seed);
  for (const Eigen::Vector3d& u : unitShape(family, segments)) {
    const Eigen::Vector3d e = offset + rotation * (scale * u);
    c.exact.push_back(e);
    c.rounded.emplace_back(roundedToFloat(e.x()), roundedToFloat(e.y()), roundedToFloat(e.z()));
  }
  // One case in three: duplicates and near-duplicates, as meshes repeat shared vertices.
  if (seed % 3 == 0)
    for (std::size_t i = 0; i < c.exact.size(); i += 5) {
      c.rounded.push_back(c.rounded[i]);
      c.rounded.emplace_back(roundedToFloat(c.exact[i].x() + 1e-9 * scale), c.rounded[i].y(),
                             c.rounded[i].z());
    }
  c.r = std::min(0.005, 0.1 * scale);  // a 1 mm body gets a 0.1 mm margin, not 5 mm
  return c;
}

struct SweepTally {
  int cases = 0, failed = 0, perturbed = 0;
  double worst_support = 0.0, worst_depth = 0.0;
};

void runCase(const SweepCase& c, SweepTally& t) {
  ++t.cases;
  const cg::StpBvOptions options{c.r, 1.0, true};
  cg::StpBvBuildReport report, exact_report;
  try {
    const cg::StpBv stpbv = cg::buildStpBv(c.rounded, options, &report);
    const cg::StpBv reference = cg::buildStpBv(c.exact, options, &exact_report);
    if (report.perturbation > 0) ++t.perturbed;
    const double eps = report.perturbation;
    const double sagitta = stpbv.largestSagitta();
    cg::SupportHint hint, reference_hint;
    for (const Eigen::Vector3d& v : ct::fibonacciDirections(500)) {
      const double h = stpbv.support(v, hint).dot(v);
      const double h_points = ct::pointSupport(c.rounded, v);
      t.worst_depth = std::max(t.worst_depth, h_points + c.r - h);
      EXPECT_GE(h, h_points + c.r - 1e-9) << c.what << ": a point is shallower than r";
      EXPECT_LE(h, h_points + stpbv.smallRadius() + sagitta + 2 * eps + 1e-9)
          << c.what << ": beyond the sagitta bound";
      const double d = std::abs(h - reference.support(v, reference_hint).dot(v));
      t.worst_support = std::max(t.worst_support, d);
      EXPECT_LE(d, 1e-5) << c.what << ": support off the double-precision STP-BV";
    }
  } catch (const std::exception& e) {
    ++t.failed;
    ADD_FAILURE() << c.what << ": " << e.what();
  }
}

void sweep(int cases, int max_segments, unsigned first_seed) {
  SweepTally t;
  for (int i = 0; i < cases; ++i)
    runCase(makeCase(first_seed + static_cast<unsigned>(i), max_segments), t);
  std::cout << "[ sweep ] " << t.cases << " cases: " << t.failed << " failed, " << t.perturbed
            << " needed the perturbation; worst support difference to double precision "
            << t.worst_support << " m\n";
  EXPECT_EQ(t.failed, 0);
}

/// Cases of the long sweep kept as regression tests: each builds, holds every point at depth >= r
/// and stays within 1e-5 m of the double-precision STP-BV.
void expectCasesHold(std::initializer_list<unsigned> seeds) {
  SweepTally t;
  for (const unsigned seed : seeds)
    runCase(makeCase(seed, 2000), t);
  EXPECT_EQ(t.failed, 0);
  EXPECT_LE(t.worst_depth, 1e-9);
  EXPECT_LE(t.worst_support, 1e-5);
}

}  // namespace

TEST(StpBvSweep, BudgetedSubset) {
  sweep(600, 256, 1000);
}

TEST(StpBvSweep, LargeTorusSectionsKeepTheirPointsInside) {
  // Three cases of the long sweep: float32 torus sections of 1.7-1.8 m with R = 1 m (enclosing
  // radius 0.87-0.9 rho), and a 16-segment one at 0.79 rho. Built with that R they left points
  // up to 0.49 m outside; R is now enlarged from 0.7 rho (kMaxEnclosingRadiusFraction).
  expectCasesHold({100799u, 101278u, 102833u});
}

TEST(StpBvSweep, MillimetreTessellationsOfManySegmentsBuild) {
  // Four of six such cases of the long sweep (the other two, seeds 101259 and 100676, take 6-7 s
  // each through the perturbation; the long sweep runs them): float32 cylinders and cones of
  // 0.5-1.6 mm with 720-2000 segments. Their faces span ~1e-3 in the gnomonic plane, where an
  // absolute collinearity tolerance of 1e-12 took every corner for a middle point ("fewer than 3
  // corners") or let the faces miss their edges; the tolerance is now relative to the face's
  // extent.
  expectCasesHold({100503u, 101082u, 101595u, 101928u});
}

TEST(StpBvSweep, ACapsuleThatNoLadderBuildsAtItsRBuildsTighter) {
  // Long sweep seed 101918: a float32 16-segment capsule of 0.6 m fails at R = 1 m under every
  // tolerance and perturbation; the build is retried with R grown (kBigRadiusNudges), which
  // gives a tighter volume, and says so.
  const SweepCase c = makeCase(101918u, 2000);
  cg::StpBvBuildReport report;
  cg::buildStpBv(c.rounded, cg::StpBvOptions{c.r, 1.0, true}, &report);
  EXPECT_GT(report.R_used, 1.0);
  EXPECT_NE(report.note.find("built with R ="), std::string::npos) << report.note;
  expectCasesHold({101918u});
}

TEST(StpBvSweep, PerturbedTessellationsStayWithinTheSupportBound) {
  // The two cases the whole 10^4-case long sweep left beyond 1e-5 m in support: float32
  // 2000-segment cylinder (0.16 m, seed 104110) and cone (0.15 m, seed 109671). Both fail below
  // the 1e-5 perturbation rung of the old ladder {1e-6, 3e-6, 1e-5} and moved 1.18e-5 and
  // 1.003e-5 m there; the 2e-6 and 5e-6 rungs keep them within 5e-6 m.
  for (const unsigned seed : {104110u, 109671u}) {
    const SweepCase c = makeCase(seed, 2000);
    cg::StpBvBuildReport report;
    cg::buildStpBv(c.rounded, cg::StpBvOptions{c.r, 1.0, true}, &report);
    EXPECT_GT(report.perturbation, 0.0) << "seed " << seed << " built unperturbed";
  }
  expectCasesHold({104110u, 109671u});
}

TEST(StpBvSweep, DISABLED_Long) {
  const char* env = std::getenv("CLEARANCE_SWEEP_CASES");
  const char* first = std::getenv("CLEARANCE_SWEEP_FIRST_SEED");  // to rerun one case
  sweep(env ? std::atoi(env) : 10000, 2000,
        first ? static_cast<unsigned>(std::strtoul(first, nullptr, 10)) : 100000u);
}
