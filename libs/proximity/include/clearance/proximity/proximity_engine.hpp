#pragma once
// One proximity cycle (METHOD.md §1): for every checked pair, body-body and body-obstacle, the
// signed distance, the witness points, the normal and the gradient dδ/dq (eq. 1-3) over the
// velocity vector (size nv, free-flyer included).
//
// Model/Data split: ProximityModel is immutable (bodies, pairs, settings); ProximityData holds
// every buffer of a cycle, sized when it is built, so computeProximity allocates nothing, throws
// nothing and takes no lock.

#include <Eigen/Geometry>
#include <vector>

#include "clearance/geometry/distance.hpp"
#include "clearance/model/data.hpp"
#include "clearance/model/model.hpp"
#include "clearance/proximity/collision_bodies.hpp"
#include "clearance/proximity/obstacle_set.hpp"
#include "clearance/proximity/pair_set.hpp"

namespace clearance::proximity {

struct ProximitySettings {
  /// Pairs whose broad-phase lower bound (distance of the bounding spheres, or GJK's own lower
  /// bound) exceeds this (m), or their activation distance plus activation_margin when larger,
  /// skip the exact query and are reported far: exact = false, that bound as their distance,
  /// zero gradient, and zero witness points (not meaningful).
  double monitoring_distance = 0.10;
  /// A pair is computed exactly up to this far (m) past its own activation distance, so that a
  /// constraint row keeps its gradient while it is released (past α + release) and a lagged
  /// frame's first-order correction has one. An obstacle whose activation equalled the
  /// monitoring distance went inexact 20 µm past α, and its row vanished in one step.
  double activation_margin = 0.02;
  geometry::DistanceSettings distance;
  bool gradients = true;
};

class ProximityModel {
 public:
  ProximityModel(std::vector<CollisionBody> bodies, PairSet pairs, int nv, int max_obstacles,
                 ProximitySettings settings);

  const std::vector<CollisionBody>& bodies() const { return bodies_; }
  const PairSet& pairs() const { return pairs_; }
  const ProximitySettings& settings() const { return settings_; }
  int nv() const { return nv_; }
  int maxObstacles() const { return max_obstacles_; }
  int bodyIndex(const std::string& link) const;

 private:
  std::vector<CollisionBody> bodies_;
  PairSet pairs_;
  int nv_;
  int max_obstacles_;
  ProximitySettings settings_;
};

struct PairResult {
  int body_a = -1;                                    ///< index into ProximityModel::bodies()
  int body_b = -1;                                    ///< -1 for a body-obstacle pair
  int obstacle = -1;                                  ///< obstacle slot, or -1 for a body-body pair
  double distance = 0.0;                              ///< signed (m); a lower bound when !exact
  double activation_distance = 0.0;                   ///< m
  Eigen::Vector3d point_a = Eigen::Vector3d::Zero();  ///< world, on a's surface
  Eigen::Vector3d point_b = Eigen::Vector3d::Zero();  ///< world, on b's (or the obstacle's)
  Eigen::Vector3d normal = Eigen::Vector3d::UnitX();  ///< world, unit, b toward a
  Eigen::VectorXd gradient;                           ///< dδ/dq over v (nv); zero when !exact
  bool exact = false;                                 ///< false: culled by the broad phase
  geometry::DistanceStatus status = geometry::DistanceStatus::Separated;
};

struct ProximityData {
  explicit ProximityData(const ProximityModel& model);

  std::vector<Eigen::Isometry3d> body_pose;  ///< link frames of the bodies, world
  std::vector<PairResult> self_pairs;        ///< one per ProximityModel::pairs() entry
  /// Per self pair: never culled by the broad phase (pairs a task names, eq. 19). Set between
  /// cycles; all zero when built.
  std::vector<char> always_exact;
  /// Body-obstacle pairs: the first `obstacle_pair_count` entries are this cycle's.
  std::vector<PairResult> obstacle_pairs;
  int obstacle_pair_count = 0;

  std::vector<geometry::DistanceCache> self_caches;
  std::vector<geometry::DistanceCache> obstacle_caches;  ///< [slot * nbodies + body]
  std::vector<std::uint64_t> obstacle_generation;        ///< per slot, to reset caches

  /// This cycle: pairs with an exact result, and pairs reported far (by the bounding spheres, or
  /// by GJK's early exit once its lower bound passed the monitoring distance).
  int exact_queries = 0;
  int culled_pairs = 0;
  double min_distance = 0.0;
};

/// The cycle: reads the body poses from `kinematics` (after forwardKinematics), runs the broad
/// phase and GJK on every pair and obstacle pair, and fills the gradients.
void computeProximity(const ProximityModel& model, const model::Model& robot,
                      const model::Data& kinematics, const ObstacleSet& obstacles,
                      ProximityData& data) noexcept;

}  // namespace clearance::proximity
