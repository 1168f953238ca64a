#include "clearance/proximity/obstacle_set.hpp"

#include "clearance/geometry/shapes.hpp"
#include "clearance/proximity/error.hpp"

namespace clearance::proximity {

std::shared_ptr<const geometry::ConvexShape> makeObstacleShape(const ObstacleConfig& c) {
  try {
    if (c.shape == "sphere") return std::make_shared<geometry::Sphere>(c.radius);
    if (c.shape == "box") return std::make_shared<geometry::Box>(c.size);
    if (c.shape == "capsule") return std::make_shared<geometry::Capsule>(c.radius, c.length);
    if (c.shape == "convex")
      return std::make_shared<geometry::ConvexPolytope>(
          geometry::ConvexPolytope::fromPoints(c.points));
  } catch (const std::exception& e) {
    throw ConfigError("obstacle '" + c.name + "': " + e.what());
  }
  throw ConfigError("obstacle '" + c.name + "': shape '" + c.shape +
                    "'; expected sphere, box, capsule or convex");
}

Obstacle makeObstacle(const ObstacleConfig& c, const model::Model& model,
                      double default_activation) {
  Obstacle o;
  o.name = c.name;
  o.shape = makeObstacleShape(c);
  if (c.frame != "world") {
    o.link = model.linkIndex(c.frame);
    if (o.link < 0)
      throw ConfigError("obstacle '" + c.name + "': frame '" + c.frame +
                        "' is neither 'world' nor a link");
  }
  o.pose.setIdentity();
  o.pose.translation() = c.pose.head<3>();
  o.pose.linear() = Eigen::Quaterniond(c.pose[6], c.pose[3], c.pose[4], c.pose[5])
                        .normalized()
                        .toRotationMatrix();
  o.activation_distance = c.activation_distance.value_or(default_activation);
  return o;
}

ObstacleSet::ObstacleSet(int capacity) : slots_(static_cast<size_t>(capacity < 0 ? 0 : capacity)) {}

int ObstacleSet::size() const {
  int n = 0;
  for (const auto& s : slots_)
    n += s.used ? 1 : 0;
  return n;
}

int ObstacleSet::find(const std::string& name) const {
  for (int i = 0; i < capacity(); ++i)
    if (slots_[i].used && slots_[i].obstacle.name == name) return i;
  return -1;
}

int ObstacleSet::add(Obstacle obstacle) {
  if (obstacle.name.empty()) throw ConfigError("obstacle: expected a non-empty name");
  if (!obstacle.shape) throw ConfigError("obstacle '" + obstacle.name + "': no shape");
  if (!obstacle.pose.matrix().allFinite())
    throw ConfigError("obstacle '" + obstacle.name + "': pose is not finite");
  if (find(obstacle.name) >= 0)
    throw ConfigError("obstacle '" + obstacle.name + "' exists already; move or remove it");
  for (int i = 0; i < capacity(); ++i) {
    if (slots_[i].used) continue;
    slots_[i].used = true;
    slots_[i].generation = next_generation_++;
    slots_[i].obstacle = std::move(obstacle);
    return i;
  }
  throw ConfigError("obstacle '" + obstacle.name + "': the set is full (" +
                    std::to_string(capacity()) + " obstacles, proximity.max_obstacles)");
}

void ObstacleSet::move(const std::string& name, const Eigen::Isometry3d& pose) {
  const int i = find(name);
  if (i < 0) throw ConfigError("obstacle '" + name + "': no such obstacle to move");
  if (!pose.matrix().allFinite()) throw ConfigError("obstacle '" + name + "': pose is not finite");
  slots_[i].obstacle.pose = pose;
}

void ObstacleSet::remove(const std::string& name) {
  const int i = find(name);
  if (i < 0) throw ConfigError("obstacle '" + name + "': no such obstacle to remove");
  slots_[i] = Slot{};
}

}  // namespace clearance::proximity
