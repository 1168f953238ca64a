// `clearance distance`: signed distance, witness points and normal of two convex shapes.
//
//   clearance distance --a SHAPE --b SHAPE [--pose-a P] [--pose-b P] [--poses FILE] [--json]
//
// SHAPE: an STP-BV `.txt`, a qhull hull file (`.otp` or `-ch.txt`, told apart from an STP-BV by
// content), `sphere:RADIUS`, `box:X,Y,Z` (full sizes) or `capsule:R,L` (L the segment length,
// along z); metres. P: "x y z qx qy qz qw", shape frame to world (unit quaternion).
// With --poses, every line of FILE is one query "pose_a pose_b" (14 numbers); the lines run in
// order as one moving pair (warm-started), one JSON line each, then a line with the median and
// 99th percentile of the time per query (µs, the computeDistance call alone).

#include <Eigen/Geometry>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "clearance/geometry/distance.hpp"
#include "clearance/geometry/error.hpp"
#include "clearance/geometry/shapes.hpp"
#include "cli.hpp"

#include <clearance/geometry/sch_io.hpp>
#include <clearance/geometry/stpbv.hpp>

namespace clearance::cli {
namespace {

using geometry::ConvexShape;

/// Largest accepted | |q| - 1 | of a pose quaternion.
constexpr double kQuaternionNormTolerance = 1e-6;

std::vector<double> shapeNumbers(const std::string& text, const std::string& prefix, size_t count,
                                 const std::string& option, const std::string& expected) {
  std::vector<double> values;
  try {
    values = parseNumberList(text.substr(prefix.size()), option);
  } catch (const UsageError&) {
    values.clear();
  }
  if (values.size() != count)
    throw UsageError(option + ": '" + text + "' is not a valid shape; expected " + expected);
  return values;
}

/// True when the file's first meaningful line is the single token "3" (qhull's dimension line);
/// an STP-BV text starts with "r R".
bool looksLikeQhullFile(const std::string& path) {
  std::ifstream in(path);
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream tokens(line);
    std::vector<std::string> words;
    for (std::string w; tokens >> w;)
      words.push_back(w);
    if (words.empty()) continue;
    return words.size() == 1 && words[0] == "3";
  }
  return false;
}

std::unique_ptr<ConvexShape> parseShape(const std::string& text, const std::string& option) {
  auto starts = [&](const char* prefix) { return text.rfind(prefix, 0) == 0; };
  try {
    if (starts("sphere:")) {
      const auto v = shapeNumbers(text, "sphere:", 1, option, "sphere:RADIUS");
      return std::make_unique<geometry::Sphere>(v[0]);
    }
    if (starts("box:")) {
      const auto v = shapeNumbers(text, "box:", 3, option, "box:X,Y,Z (full sizes, m)");
      return std::make_unique<geometry::Box>(v[0], v[1], v[2]);
    }
    if (starts("capsule:")) {
      const auto v =
          shapeNumbers(text, "capsule:", 2, option, "capsule:R,L (radius and segment length, m)");
      return std::make_unique<geometry::Capsule>(v[0], v[1]);
    }
  } catch (const geometry::GeometryError& e) {
    throw UsageError(option + ": '" + text + "': " + e.what());
  }
  std::ifstream probe(text);
  if (!probe)
    throw UsageError(option + ": '" + text +
                     "' is neither a readable file nor sphere:R, box:X,Y,Z or capsule:R,L");
  if (looksLikeQhullFile(text))
    return std::make_unique<geometry::ConvexPolytope>(
        geometry::ConvexPolytope::fromPoints(geometry::readPolyhedronPoints(text)));
  return std::make_unique<geometry::StpBv>(geometry::readStpBvText(text));
}

/// Pose from 7 numbers "x y z qx qy qz qw" starting at values[offset].
Eigen::Isometry3d poseFromNumbers(const std::vector<double>& values, size_t offset,
                                  const std::string& what) {
  const Eigen::Quaterniond q(values[offset + 6], values[offset + 3], values[offset + 4],
                             values[offset + 5]);
  const double norm = q.norm();
  if (!(std::abs(norm - 1.0) <= kQuaternionNormTolerance)) {
    std::ostringstream message;
    message.precision(17);
    message << what << ": the quaternion (qx qy qz qw) has norm " << norm
            << ", expected a unit quaternion (norm within 1e-6 of 1)";
    throw UsageError(message.str());
  }
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear() = q.normalized().toRotationMatrix();
  pose.translation() = Eigen::Vector3d(values[offset], values[offset + 1], values[offset + 2]);
  return pose;
}

Eigen::Isometry3d parsePose(const std::string& text, const std::string& option) {
  const auto values = parseNumberList(text, option);
  if (values.size() != 7)
    throw UsageError(option + ": '" + text + "' has " + std::to_string(values.size()) +
                     " numbers, expected 7: \"x y z qx qy qz qw\"");
  return poseFromNumbers(values, 0, option);
}

nlohmann::json vectorJson(const Eigen::Vector3d& v) {
  return {v.x(), v.y(), v.z()};
}

nlohmann::json resultJson(const geometry::DistanceResult& r) {
  return {{"distance", r.distance},
          {"point_a", vectorJson(r.point_a)},
          {"point_b", vectorJson(r.point_b)},
          {"normal", vectorJson(r.normal)},
          {"status", geometry::toString(r.status)},
          {"iterations", r.iterations}};
}

void printText(const geometry::DistanceResult& r) {
  std::cout.precision(17);
  std::cout << "distance " << r.distance << " m (" << geometry::toString(r.status) << ", "
            << r.iterations << " iterations)\n"
            << "point_a " << r.point_a.transpose() << "\npoint_b " << r.point_b.transpose()
            << "\nnormal  " << r.normal.transpose() << "\n";
}

int runDistance(const std::vector<std::string>& argv) {
  const Args args(argv, {"json"}, {"a", "b", "pose-a", "pose-b", "poses"});
  const bool json = args.flag("json");
  const auto shape_a = parseShape(args.require("a"), "--a");
  const auto shape_b = parseShape(args.require("b"), "--b");
  geometry::DistanceCache cache;

  const auto poses_file = args.get("poses");
  if (!poses_file) {
    const auto pose_a_text = args.get("pose-a");
    const auto pose_b_text = args.get("pose-b");
    const Eigen::Isometry3d pose_a =
        pose_a_text ? parsePose(*pose_a_text, "--pose-a") : Eigen::Isometry3d::Identity();
    const Eigen::Isometry3d pose_b =
        pose_b_text ? parsePose(*pose_b_text, "--pose-b") : Eigen::Isometry3d::Identity();
    const auto result = geometry::computeDistance(*shape_a, pose_a, *shape_b, pose_b, cache);
    if (json)
      std::cout << resultJson(result).dump() << "\n";
    else
      printText(result);
    return 0;
  }
  if (args.get("pose-a") || args.get("pose-b"))
    throw UsageError("--poses cannot be combined with --pose-a/--pose-b");

  std::ifstream in(*poses_file);
  if (!in) throw UsageError("--poses: cannot read '" + *poses_file + "'");
  std::vector<std::pair<Eigen::Isometry3d, Eigen::Isometry3d>> queries;
  std::string line;
  for (int number = 1; std::getline(in, line); ++number) {
    const auto first = line.find_first_not_of(" \t\r");
    if (first == std::string::npos || line[first] == '#') continue;
    const std::string where = "--poses " + *poses_file + " line " + std::to_string(number);
    const auto values = parseNumberList(line, where);
    if (values.size() != 14)
      throw UsageError(where + ": " + std::to_string(values.size()) +
                       " numbers, expected 14 (pose a then pose b, each x y z qx qy qz qw)");
    queries.emplace_back(poseFromNumbers(values, 0, where + " pose a"),
                         poseFromNumbers(values, 7, where + " pose b"));
  }
  if (queries.empty()) throw UsageError("--poses: '" + *poses_file + "' holds no query");

  std::vector<geometry::DistanceResult> results(queries.size());
  std::vector<double> microseconds(queries.size());
  for (size_t i = 0; i < queries.size(); ++i) {
    const auto start = std::chrono::steady_clock::now();
    results[i] =
        geometry::computeDistance(*shape_a, queries[i].first, *shape_b, queries[i].second, cache);
    const auto stop = std::chrono::steady_clock::now();
    microseconds[i] = std::chrono::duration<double, std::micro>(stop - start).count();
  }
  for (const auto& r : results) {
    if (json)
      std::cout << resultJson(r).dump() << "\n";
    else
      printText(r);
  }
  std::vector<double> sorted = microseconds;
  std::sort(sorted.begin(), sorted.end());
  const size_t n = sorted.size();
  const double median = n % 2 ? sorted[n / 2] : 0.5 * (sorted[n / 2 - 1] + sorted[n / 2]);
  const size_t p99_index = static_cast<size_t>(std::ceil(0.99 * static_cast<double>(n))) - 1;
  const double p99 = sorted[std::min(p99_index, n - 1)];
  if (json)
    std::cout << nlohmann::json{{"queries", n}, {"median_us", median}, {"p99_us", p99}}.dump()
              << "\n";
  else
    std::cout << n << " queries: median " << median << " us, p99 " << p99 << " us\n";
  return 0;
}

}  // namespace

CLEARANCE_CLI_VERB("distance", "signed distance, witness points and normal of two convex shapes",
                   runDistance);

}  // namespace clearance::cli
