#pragma once
// The deployment file (YAML), `robot:` and `proximity:` sections. Later work adds sections; an
// unknown key inside a known section is refused with its name, so a typo never silently falls
// back to a default.
//
// Paths are resolved from the file's own folder; `${CLEARANCE_SHARED}` expands to the shared data
// folder ($CLEARANCE_SHARED, else ../shared beside the checkout), `${VAR}` to any environment
// variable, and a leading `~/` to $HOME.

#include <Eigen/Core>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace clearance::proximity {

struct RobotConfig {
  std::string urdf;                                  ///< absolute path
  std::map<std::string, std::string> package_paths;  ///< package name -> folder
  bool floating_base = false;
  /// Joint values (by joint name) of the reference posture used to report pairs in contact;
  /// joints not named stay at the neutral configuration.
  std::map<std::string, double> reference_posture;
};

struct Radii {
  double r = 0.005;  ///< small radius of the STP-BVs (m)
  double R = 1.0;    ///< big radius (m)
};

/// A pair pattern: two entries, each a link name, a glob over body names (`*` and `?`), or a
/// group name.
using PairPattern = std::pair<std::string, std::string>;

struct PairsConfig {
  enum class Mode {
    Explicit,   ///< the `include` patterns, minus `exclude`
    Srdf,       ///< every candidate minus the SRDF's disable_collisions
    All,        ///< every candidate (minus same-body and adjacent pairs)
    Automatic,  ///< every candidate minus never-close and always-in-contact pairs, by sampling
  };
  Mode mode = Mode::All;
  std::map<std::string, std::vector<std::string>> groups;  ///< group name -> link names/globs
  std::vector<PairPattern> include;
  std::vector<PairPattern> exclude;  ///< applies in every mode
  std::string srdf;                  ///< for Mode::Srdf (absolute path)
  int samples = 2000;                ///< random configurations for Mode::Automatic
  unsigned seed = 1;
  /// Per-pair activation distances (m) overriding the default, by pattern.
  std::vector<std::pair<PairPattern, double>> activation_overrides;
};

struct ObstacleConfig {
  std::string name;
  std::string shape;  ///< sphere | box | capsule | convex
  double radius = 0.0;
  double length = 0.0;
  Eigen::Vector3d size = Eigen::Vector3d::Zero();  ///< box full sizes
  std::vector<Eigen::Vector3d> points;             ///< convex
  std::string frame = "world";                     ///< "world" or a link name
  Eigen::Matrix<double, 7, 1> pose;                ///< x y z qx qy qz qw in the frame
  std::optional<double> activation_distance;
};

struct ProximityConfig {
  Radii radii;
  std::map<std::string, Radii> overrides;  ///< per link
  double activation_distance = 0.01;       ///< α of eq. 14 (m), default for every pair
  /// Pairs whose broad-phase lower bound exceeds this (m) are culled: reported far, no GJK.
  double monitoring_distance = 0.10;
  std::string cache_dir;  ///< STP-BV cache folder (absolute); empty disables the cache
  PairsConfig pairs;
  std::vector<ObstacleConfig> obstacles;
  int max_obstacles = 16;
};

struct DeploymentConfig {
  std::string path;  ///< the file it was read from
  RobotConfig robot;
  ProximityConfig proximity;
};

/// Reads a deployment file. Throws ConfigError naming the file, key and value on: a missing file,
/// malformed YAML, an unknown key in a known section, a wrong type or out-of-range value.
DeploymentConfig loadDeploymentConfig(const std::string& path);

/// The shared data folder (`${CLEARANCE_SHARED}` in configs).
std::string sharedDataDirectory();

/// Expands ${VAR} and ~/ and resolves a relative path against `base_directory`.
std::string resolveConfigPath(const std::string& value, const std::string& base_directory);

}  // namespace clearance::proximity
