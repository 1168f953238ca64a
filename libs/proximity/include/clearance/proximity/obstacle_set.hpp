#pragma once
// Obstacles: convex shapes in the world or attached to a link, added, moved and removed at run
// time. The set has a fixed capacity chosen at start, so the proximity cycle's buffers for
// obstacle pairs are allocated once; add() itself allocates (it makes the shape) and belongs to
// the non-real-time side of a service.

#include <Eigen/Geometry>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "clearance/geometry/convex_shape.hpp"
#include "clearance/model/model.hpp"
#include "clearance/proximity/config_types.hpp"

namespace clearance::proximity {

struct Obstacle {
  std::string name;
  std::shared_ptr<const geometry::ConvexShape> shape;
  int link = -1;  ///< the link it is attached to; -1 for the world
  Eigen::Isometry3d pose =
      Eigen::Isometry3d::Identity();  ///< shape frame in the world or link frame
  double activation_distance = 0.1;   ///< m
};

/// The shape an obstacle description names (sphere, box, capsule, convex). Throws ConfigError.
std::shared_ptr<const geometry::ConvexShape> makeObstacleShape(const ObstacleConfig& config);

/// An obstacle from its description; `frame` is resolved against the model's links.
Obstacle makeObstacle(const ObstacleConfig& config, const model::Model& model,
                      double default_activation);

class ObstacleSet {
 public:
  explicit ObstacleSet(int capacity);

  /// Adds an obstacle in a free slot and returns the slot. Throws ConfigError when the set is
  /// full, the name is taken, or the pose is not finite.
  int add(Obstacle obstacle);
  /// Moves a known obstacle (pose in its frame). Throws ConfigError for an unknown name.
  void move(const std::string& name, const Eigen::Isometry3d& pose);
  /// Removes a known obstacle. Throws ConfigError for an unknown name.
  void remove(const std::string& name);

  int capacity() const { return static_cast<int>(slots_.size()); }
  int size() const;
  /// The obstacle in slot i, or nullptr when the slot is free.
  const Obstacle* slot(int i) const { return slots_[i].used ? &slots_[i].obstacle : nullptr; }
  /// Changes whenever slot i gets a new obstacle, so warm-start caches can be reset.
  std::uint64_t generation(int i) const { return slots_[i].generation; }
  int find(const std::string& name) const;

 private:
  struct Slot {
    bool used = false;
    std::uint64_t generation = 0;
    Obstacle obstacle;
  };
  std::vector<Slot> slots_;
  std::uint64_t next_generation_ = 1;
};

}  // namespace clearance::proximity
