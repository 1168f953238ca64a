// clearance_stpbv_cache_bench: reading a body's STP-BV back from the cache, the binary layout
// (stpbv_binary.hpp, what the cache writes) against the text layout (sch_io.hpp, what it wrote
// before), on bodies of 500, 2000 and 5000 hull vertices (points on an ellipsoid, as a dense STL
// hull), beside the time to build the same body. Prints medians of 7 reads and the ratio; the
// issue-8 target is a binary read ≥ 20x faster than the text one.

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <random>
#include <string>
#include <vector>

#include "clearance/geometry/sch_io.hpp"
#include "clearance/geometry/stpbv_binary.hpp"
#include "clearance/geometry/stpbv_builder.hpp"
#include "clearance/geometry/stpbv_mesh.hpp"
#include "clearance/geometry/stpbv_simplify.hpp"

namespace cg = clearance::geometry;
using Clock = std::chrono::steady_clock;

namespace {

double seconds(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double>(b - a).count();
}

template <typename F>
double median(F&& f, int runs = 7) {
  std::vector<double> t;
  for (int i = 0; i < runs; ++i) {
    const auto a = Clock::now();
    f();
    t.push_back(seconds(a, Clock::now()));
  }
  std::sort(t.begin(), t.end());
  return t[t.size() / 2];
}

std::vector<Eigen::Vector3d> ellipsoid(int n, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> g;
  std::vector<Eigen::Vector3d> points;
  for (int i = 0; i < n; ++i) {
    Eigen::Vector3d v(g(rng), g(rng), g(rng));
    v.normalize();
    points.emplace_back(0.06 * v.x(), 0.04 * v.y(), 0.12 * v.z());
  }
  return points;
}

}  // namespace

int main() {
  const std::string dir =
      (std::filesystem::temp_directory_path() / "clearance-stpbv-cache-bench").string();
  std::filesystem::create_directories(dir);
  std::printf("%8s %9s %9s %9s %12s %14s %13s %7s %10s\n", "points", "patches", "build s",
              "volume s", "text read s", "binary read s", "(of it parse)", "ratio", "binary KB");
  double worst_ratio = 1e300, build_and_volume_5000 = 0.0;
  for (int n : {500, 2000, 5000}) {
    const auto points = ellipsoid(n, 7);
    const auto b0 = Clock::now();
    const cg::StpBv built = cg::buildStpBv(points, {0.005, 1.0, true});
    const double build = seconds(b0, Clock::now());
    const auto v0 = Clock::now();
    const auto volume = cg::integrateStpBvVolume(built);
    const double volume_s = seconds(v0, Clock::now());
    if (!volume) std::printf("(the patch integral refused the %d-point body)\n", n);
    if (n == 5000) build_and_volume_5000 = build + volume_s;
    const std::string text = dir + "/body.txt", binary = dir + "/body.stpbv";
    cg::writeStpBvText(built, text);
    cg::writeStpBvBinary(built.description(), binary);
    const double t_text = median([&] { const cg::StpBv s = cg::readStpBvText(text); });
    const double t_binary = median([&] { const cg::StpBv s(cg::readStpBvBinary(binary)); });
    const double t_parse = median([&] { const auto d = cg::readStpBvBinary(binary); });
    const double ratio = t_text / t_binary;
    worst_ratio = std::min(worst_ratio, ratio);
    std::printf("%8d %9d %9.3f %9.3f %12.5f %14.5f %13.5f %6.1fx %10.0f\n", n, built.patchCount(),
                build, volume_s, t_text, t_binary, t_parse, ratio,
                static_cast<double>(std::filesystem::file_size(binary)) / 1024.0);
  }
  std::printf("target: binary cache read >= 20x faster than the text one: %s (worst %.1fx)\n",
              worst_ratio >= 20 ? "met" : "NOT met", worst_ratio);
  {
    // Bounded simplification of the 5000-vertex body at max_error 2 mm.
    const auto points = ellipsoid(5000, 7);
    cg::StpBvSimplifyReport report;
    const auto s0 = Clock::now();
    cg::simplifyStpBv(points, {0.005, 1.0, true}, {0.002, 0}, &report);
    const double simplify = seconds(s0, Clock::now());
    std::printf(
        "simplified (max_error 2 mm): %d -> %d vertices in %.2f s (%d rounds; target <= 1 s: "
        "%s)\n",
        report.hull_vertices, report.vertices, simplify, report.rounds,
        simplify <= 1.0 ? "met" : "NOT met");
  }
  std::printf("target: build and volume of the 5000-vertex body <= 2 s: %s (%.2f s)\n",
              build_and_volume_5000 <= 2.0 ? "met" : "NOT met", build_and_volume_5000);
  std::filesystem::remove_all(dir);
  return 0;
}
