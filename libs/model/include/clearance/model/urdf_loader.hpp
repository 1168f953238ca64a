#pragma once
// Loading a robot from a URDF: the kinematic model plus each link's collision point set.

#include <Eigen/Core>
#include <string>
#include <vector>

#include "clearance/model/model.hpp"
#include "clearance/model/package_paths.hpp"

namespace clearance::model {

struct LoadOptions {
  PackagePaths package_paths;
  bool floating_base = false;  ///< add a free-flyer at the root
  bool load_geometry = true;   ///< read collision meshes and primitives
  /// Points per circle used to bound cylinders (circumscribed polygons) and subdivision level of
  /// the icosphere bounding spheres: primitives become point sets that contain them.
  int cylinder_segments = 24;
  int sphere_subdivisions = 1;
};

/// The collision geometry of one link: the points of all its <collision> elements, placed by
/// their <origin> and mesh scale, in the link frame, exact duplicates merged.
struct BodyGeometry {
  std::string link;
  int link_index = -1;
  std::vector<Eigen::Vector3d> points;
  Eigen::Vector3d aabb_min = Eigen::Vector3d::Zero();
  Eigen::Vector3d aabb_max = Eigen::Vector3d::Zero();
};

struct RobotDescription {
  Model model;
  std::vector<BodyGeometry> bodies;   ///< links with collision geometry, in link order
  std::vector<std::string> warnings;  ///< things ignored on the way (mimic on a fixed joint, ...)
  std::string urdf_path;
};

/// Loads a URDF file. Throws ModelError naming the file, element and value on any problem: a
/// missing or malformed file, a kinematic loop or a link with two parents, an unknown package, a
/// missing mesh, an unsupported geometry, a mimic joint whose leader is missing.
RobotDescription loadUrdf(const std::string& path, const LoadOptions& options);

/// Same from a URDF text; `source_name` is used in messages and relative paths resolve against
/// `base_directory`.
RobotDescription loadUrdfString(const std::string& xml, const std::string& source_name,
                                const std::string& base_directory, const LoadOptions& options);

}  // namespace clearance::model
