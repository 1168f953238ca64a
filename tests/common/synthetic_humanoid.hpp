#pragma once
// A synthetic 30-link humanoid with real binary STL meshes (issue 8): the kind of robot a user
// brings, whose links are float32 tessellations of 2-5k triangles (UV ellipsoids, capsules and
// many-segment cylinders, each turned by a seeded phase about its axis so that no coordinate is
// round). Written to a folder as robot.urdf and meshes/*.stl, loaded by the ordinary URDF and
// mesh loaders. For the proximity tests and benchmarks.

#include <string>
#include <vector>

namespace clearance::testing {

struct SyntheticHumanoid {
  std::string urdf;                ///< path of robot.urdf
  std::vector<std::string> links;  ///< the 30 links, each with one mesh
  std::vector<int> triangles;      ///< per link, in the same order
};

/// Writes the robot under `dir` (created by the caller). The same seed writes the same files.
SyntheticHumanoid writeSyntheticHumanoid(const std::string& dir, unsigned seed = 1);

/// A deployment file for it under `dir` (returns its path): floating base, r = 5 mm, R = 1 m,
/// pair mode `mode` (automatic: with `samples` seeded configurations), the body cache in
/// `cache` (none: no cache).
std::string writeSyntheticHumanoidDeployment(const std::string& dir, const SyntheticHumanoid& robot,
                                             const std::string& mode = "automatic",
                                             const std::string& cache = "none", int samples = 300);

}  // namespace clearance::testing
