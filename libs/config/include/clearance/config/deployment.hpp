#pragma once
// The deployment file (YAML): `robot:`, `proximity:`, `control:`, `scenario:`, `dds:` and
// `services:`. An unknown section, or an unknown key inside a known one, is refused with its name,
// so a typo never silently falls back to a default.
//
// Paths are resolved from the file's own folder; `${CLEARANCE_SHARED}` expands to the shared data
// folder ($CLEARANCE_SHARED, else ../shared beside the checkout), `${VAR}` to any environment
// variable, and a leading `~/` to $HOME.

#include <Eigen/Core>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace clearance::config {

struct RobotConfig {
  std::string urdf;                                  ///< absolute path
  std::map<std::string, std::string> package_paths;  ///< package name -> folder
  bool floating_base = false;
  /// Joint values (by joint name) of the reference posture used to report pairs in contact;
  /// joints not named stay at the neutral configuration.
  std::map<std::string, double> reference_posture;
  /// Roles (head, right_gripper, left_foot, ...) -> link names, so one scenario file runs on
  /// every robot.
  std::map<std::string, std::string> frames;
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
  /// What a body is to the distance queries: its STP-BV (METHOD.md §1, the default) or its
  /// polyhedral convex hull, for the comparison of the paper's Fig. 4 (gradients that jump when
  /// the witness features change). Pair selection uses the STP-BVs in both cases.
  enum class Volumes { StpBv, Hull };
  Volumes volumes = Volumes::StpBv;
  Radii radii;
  std::map<std::string, Radii> overrides;  ///< per link
  /// Bounded simplification of the bodies (geometry::simplifyStpBv): max_error > 0 turns it on;
  /// max_vertices is a target that max_error wins over. `links` overrides both per link.
  struct Simplify {
    double max_error = 0.0;  ///< m; 0: off
    int max_vertices = 0;    ///< 0: no target
  };
  Simplify simplify;
  std::map<std::string, Simplify> simplify_links;
  double activation_distance = 0.01;  ///< α of eq. 14 (m), default for every pair
  /// Pairs whose broad-phase lower bound exceeds this (m) are culled: reported far, no GJK.
  double monitoring_distance = 0.10;
  std::string cache_dir;  ///< STP-BV cache folder (absolute); empty disables the cache
  PairsConfig pairs;
  std::vector<ObstacleConfig> obstacles;
  int max_obstacles = 16;
};

/// The controller's gains and limits (METHOD.md §2-4). Every time constant follows from
/// rate_hz, the one source of the control period dt = 1 / rate_hz.
struct ControlConfig {
  double rate_hz = 200.0;
  double lambda = 2.0;              ///< default task gain λ of ė* = −λe (1/s)
  double mu = 10.0;                 ///< transition decay μ of eq. 6-7 (1/s)
  double kappa = 0.5;               ///< joint-limit gain κ of eq. 8 (1/s)
  double collision_gain = 10.0;     ///< λ of the self-collision task (1/s)
  int collision_rows = 5;           ///< N_c of the multi-dimensional task (eq. 18)
  double damping = 1e-3;            ///< damping factor used below damping_threshold
  double damping_threshold = 1e-3;  ///< singular values below this are damped
  /// Largest joint-velocity step one level may add (rad/s, 2-norm); see control::DampingSettings.
  double trust_radius = 1.0;
  /// Step damping (σ threshold) of the levels below the collision task; see control::LevelStack.
  double goal_damping = 0.1;
  /// Step memory ε₁ (m/rad) of the same levels: their step is damped toward the previous
  /// cycle's, so it follows a change of its residual at most 1/(2ε₁) per m/s; 0: off. See
  /// control::LevelStack::Level::step_memory.
  double goal_step_memory = 0.3;
  double max_acceleration = 20.0;  ///< q̈_max (rad/s²): the stop ramp's slope
  int staleness_states = 3;        ///< inputs older than this many states stop the robot
  double stop_ramp = 0.1;          ///< s; lengthened to ‖q̇_max‖∞ / q̈_max when too short
  int max_levels = 8;              ///< levels of the stack, fixed when it is built
  int max_rows = 64;               ///< rows of one level
  double velocity_limit_scale = 1.0;  ///< of the URDF's velocity limits
  double joint_limit_margin = 0.05;   ///< activation thresholds, as a fraction of the range
  std::string transition = "task";    ///< task (eq. 7) | joint (joint-space blend) | plain
  /// projection (eq. 4-5) | hqp (hierarchical QP with inequalities: velocity dampers for the
  /// collision tasks, joint limits as bounds of a top level).
  std::string solver = "projection";
  int hqp_max_iterations = 50;      ///< active-set iterations per level
  bool acceleration_bounds = true;  ///< hqp: |q̇ − q̇(τ⁻)| ≤ q̈_max·dt at the top level
  double position_bound_gain = 10.0;  ///< hqp: q̇ toward a joint limit ≤ this × its distance (1/s)
  /// projection: fix joints that could no longer stop before a position limit, and solve again
  /// without them (control::ControllerSettings::joint_clamping).
  bool joint_clamping = false;
  double clamp_deceleration = 10.0;  ///< rad/s², of a clamped joint; at most max_acceleration
  double damper_damping = 0.2;       ///< hqp: ξ of the velocity dampers (m/s)
  double damper_security = 0.005;    ///< hqp: δ_s of the velocity dampers (m)
  double damper_influence = 0.05;    ///< hqp: δ_i, at least each pair's activation (m)
  int damper_rows = 16;              ///< hqp: rows of a collision task's dampers
  /// hqp: per-pair damper settings, `{pair: [A, B], damping, security, influence}` with glob
  /// patterns over link names (or an obstacle name), either order; later entries win.
  struct DamperOverride {
    PairPattern pair;
    std::optional<double> damping, security, influence;
  };
  std::vector<DamperOverride> damper_overrides;
};

/// The highest DDS domain id: with the RTPS standard port mapping (7400 + 250 * domain + ...)
/// higher ids put the UDP ports above 65535.
constexpr int kMaxDomainId = 232;

/// The QoS profile file used when a deployment names none: config/qos/clearance.xml of the
/// source tree (CLEARANCE_DEFAULT_QOS_PROFILES at configure time, for installs elsewhere).
std::string defaultQosProfilesPath();

/// `dds:`: where the services meet. Every service of a deployment must agree on both, so they
/// live in the one file rather than on each command line.
struct DdsConfig {
  int domain = 0;  ///< 0..kMaxDomainId; see effectiveDomain for the overrides
  /// Fast DDS XML profile file (absolute). A relative `qos_profiles:` resolves from the
  /// deployment file's folder, like every other path of the file, and must exist.
  std::string qos_profiles = defaultQosProfilesPath();
};

/// `services.<name>:`: how a service's loop thread runs on its host.
struct ServiceConfig {
  int cpu = -1;      ///< core the loop thread is pinned to, 0..1023; -1: not pinned
  int priority = 0;  ///< SCHED_FIFO priority 1..99 of the loop thread; 0: the default scheduler
};

struct ServicesConfig {
  ServiceConfig robot_state;
  ServiceConfig proximity;
  ServiceConfig controller;
  ServiceConfig sequencer;
};

struct DeploymentConfig {
  std::string path;  ///< the file it was read from
  RobotConfig robot;
  ProximityConfig proximity;
  ControlConfig control;
  std::string scenario;  ///< absolute path of the scenario file; empty when none
  DdsConfig dds;
  ServicesConfig services;
};

/// The domain a service joins: `cli_domain` (its --domain option) when given, else the
/// environment variable CLEARANCE_DOMAIN_ID when set and not empty, else `dds.domain`. Throws
/// ConfigError naming the source when the chosen value is not an integer in [0, kMaxDomainId].
int effectiveDomain(const DdsConfig& dds, std::optional<int> cli_domain);

/// The QoS profile file a service loads: the environment variable CLEARANCE_QOS_PROFILES when
/// set and not empty (the tests point it at config/qos/test.xml), else `dds.qos_profiles`.
std::string effectiveQosProfiles(const DdsConfig& dds);

/// Reads a deployment file. Throws ConfigError naming the file, key and value on: a missing file,
/// malformed YAML, an unknown key in a known section, a wrong type or out-of-range value.
DeploymentConfig loadDeploymentConfig(const std::string& path);

/// The shared data folder (`${CLEARANCE_SHARED}` in configs).
std::string sharedDataDirectory();

/// Expands ${VAR} and ~/ and resolves a relative path against `base_directory`.
std::string resolveConfigPath(const std::string& value, const std::string& base_directory);

}  // namespace clearance::config
