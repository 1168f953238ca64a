#include "clearance/proximity/proximity_engine.hpp"

#include <limits>

#include "clearance/model/kinematics.hpp"

namespace clearance::proximity {

ProximityModel::ProximityModel(std::vector<CollisionBody> bodies, PairSet pairs, int nv,
                               int max_obstacles, ProximitySettings settings)
    : bodies_(std::move(bodies)),
      pairs_(std::move(pairs)),
      nv_(nv),
      max_obstacles_(max_obstacles),
      settings_(settings) {
  for (CollisionBody& b : bodies_)
    if (!b.shape) b.shape = b.volume;  // bodies built by hand: their STP-BV
}

int ProximityModel::bodyIndex(const std::string& link) const {
  for (int i = 0; i < static_cast<int>(bodies_.size()); ++i)
    if (bodies_[i].link == link) return i;
  return -1;
}

ProximityData::ProximityData(const ProximityModel& model)
    : body_pose(model.bodies().size(), Eigen::Isometry3d::Identity()),
      self_pairs(model.pairs().pairs.size()),
      always_exact(model.pairs().pairs.size(), 0),
      obstacle_pairs(static_cast<size_t>(model.maxObstacles()) * model.bodies().size()),
      self_caches(model.pairs().pairs.size()),
      obstacle_caches(static_cast<size_t>(model.maxObstacles()) * model.bodies().size()),
      obstacle_generation(static_cast<size_t>(model.maxObstacles()), 0) {
  for (size_t k = 0; k < self_pairs.size(); ++k) {
    const BodyPair& p = model.pairs().pairs[k];
    self_pairs[k].body_a = p.a;
    self_pairs[k].body_b = p.b;
    self_pairs[k].activation_distance = p.activation_distance;
    self_pairs[k].gradient = Eigen::VectorXd::Zero(model.nv());
  }
  for (auto& r : obstacle_pairs)
    r.gradient = Eigen::VectorXd::Zero(model.nv());
}

namespace {

/// Lower bound of the distance of two shapes from their bounding spheres.
inline double boundDistance(const geometry::BoundingSphere& a, const Eigen::Isometry3d& pa,
                            const geometry::BoundingSphere& b, const Eigen::Isometry3d& pb) {
  return ((pa * a.center) - (pb * b.center)).norm() - a.radius - b.radius;
}

/// Exact query or broad-phase cull of one pair; `link_b` < 0 for a world-fixed shape b.
void evaluatePair(const ProximityModel& model, const model::Model& robot, const model::Data& kin,
                  const geometry::ConvexShape& a, const Eigen::Isometry3d& pose_a, int link_a,
                  const geometry::ConvexShape& b, const Eigen::Isometry3d& pose_b, int link_b,
                  geometry::DistanceCache& cache, PairResult& out, ProximityData& data,
                  bool always_exact) {
  const ProximitySettings& s = model.settings();
  // A pair is monitored up to the monitoring distance, and never culled inside its own
  // activation distance plus the margin (an obstacle's may exceed the monitoring distance). A
  // pair a task names (eq. 19) is never culled.
  const double monitored =
      always_exact ? std::numeric_limits<double>::infinity()
                   : std::max(s.monitoring_distance, out.activation_distance + s.activation_margin);
  auto reportFar = [&](double lower_bound) {
    if (out.exact) out.gradient.setZero();
    out.exact = false;
    out.distance = lower_bound;
    out.point_a.setZero();
    out.point_b.setZero();
    out.normal = Eigen::Vector3d::UnitX();
    out.status = geometry::DistanceStatus::EarlyExit;
    ++data.culled_pairs;
  };
  const double bound = boundDistance(a.boundingSphere(), pose_a, b.boundingSphere(), pose_b);
  if (bound > monitored) {
    reportFar(bound);
    return;
  }
  geometry::DistanceSettings ds = s.distance;
  ds.early_exit_distance = monitored;
  const geometry::DistanceResult r = geometry::computeDistance(a, pose_a, b, pose_b, cache, ds);
  if (r.status == geometry::DistanceStatus::EarlyExit) {
    reportFar(r.distance);
    return;
  }
  out.distance = r.distance;
  out.status = r.status;
  out.exact = true;
  ++data.exact_queries;
  out.point_a = r.point_a;
  out.point_b = r.point_b;
  out.normal = r.normal;
  if (!s.gradients) return;
  // Eq. 1: dδ/dq = n^T (J_{SP1} - J_{SP2}), the witness points taken as fixed in their bodies
  // (eq. 2-3); n points from b toward a, so moving a along n increases δ.
  out.gradient.setZero();
  model::addProjectedPointJacobian(robot, kin, link_a, r.point_a, r.normal, 1.0, out.gradient);
  if (link_b >= 0)
    model::addProjectedPointJacobian(robot, kin, link_b, r.point_b, r.normal, -1.0, out.gradient);
}

}  // namespace

void computeProximity(const ProximityModel& model, const model::Model& robot,
                      const model::Data& kin, const ObstacleSet& obstacles,
                      ProximityData& data) noexcept {
  const auto& bodies = model.bodies();
  const int nb = static_cast<int>(bodies.size());
  for (int i = 0; i < nb; ++i) {
    Eigen::Isometry3d& T = data.body_pose[i];
    T.linear() = kin.link_rotation[bodies[i].link_index];
    T.translation() = kin.link_position[bodies[i].link_index];
  }
  data.exact_queries = 0;
  data.culled_pairs = 0;
  data.min_distance = std::numeric_limits<double>::infinity();

  for (size_t k = 0; k < data.self_pairs.size(); ++k) {
    PairResult& out = data.self_pairs[k];
    const CollisionBody& a = bodies[out.body_a];
    const CollisionBody& b = bodies[out.body_b];
    evaluatePair(model, robot, kin, *a.shape, data.body_pose[out.body_a], a.link_index, *b.shape,
                 data.body_pose[out.body_b], b.link_index, data.self_caches[k], out, data,
                 data.always_exact[k] != 0);
    if (out.distance < data.min_distance) data.min_distance = out.distance;
  }

  data.obstacle_pair_count = 0;
  const int slots = std::min(obstacles.capacity(), model.maxObstacles());
  for (int slot = 0; slot < slots; ++slot) {
    const Obstacle* o = obstacles.slot(slot);
    if (!o) continue;
    const bool fresh = data.obstacle_generation[slot] != obstacles.generation(slot);
    data.obstacle_generation[slot] = obstacles.generation(slot);
    Eigen::Isometry3d pose_o = o->pose;
    if (o->link >= 0) {
      Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
      T.linear() = kin.link_rotation[o->link];
      T.translation() = kin.link_position[o->link];
      pose_o = T * o->pose;
    }
    for (int i = 0; i < nb; ++i) {
      if (bodies[i].link_index == o->link)
        continue;  // an obstacle held by a body is not its collision
      geometry::DistanceCache& cache = data.obstacle_caches[static_cast<size_t>(slot) * nb + i];
      if (fresh) cache.reset();
      PairResult& out = data.obstacle_pairs[data.obstacle_pair_count++];
      if (fresh || out.obstacle != slot || out.body_a != i) {
        out.gradient.setZero();  // this entry held another pair last cycle
        out.exact = false;
      }
      out.body_a = i;
      out.body_b = -1;
      out.obstacle = slot;
      out.activation_distance = o->activation_distance;
      evaluatePair(model, robot, kin, *bodies[i].shape, data.body_pose[i], bodies[i].link_index,
                   *o->shape, pose_o, o->link, cache, out, data, false);
      if (out.distance < data.min_distance) data.min_distance = out.distance;
    }
  }
}

}  // namespace clearance::proximity
