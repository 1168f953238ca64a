#pragma once
// Resolving the mesh URIs of a URDF: package://NAME/..., file://..., and relative paths.

#include <map>
#include <string>
#include <vector>

namespace clearance::model {

/// Folders where ROS-style packages are found. A package NAME is looked up in the folders added
/// for NAME (config file, `--package-path NAME=DIR`), then in each folder D of ROS_PACKAGE_PATH
/// (D/NAME, or D itself when its basename or its package.xml's <name> is NAME).
class PackagePaths {
 public:
  void add(const std::string& package, const std::string& directory);
  /// Parses "NAME=DIR"; throws ModelError when there is no '=' or a side is empty.
  void addSpec(const std::string& spec);
  /// Also searches the folders of $ROS_PACKAGE_PATH (on by default).
  void useRosPackagePath(bool use) { use_ros_package_path_ = use; }

  /// The folder of package `name`; empty when it is not found. `searched` receives every place
  /// looked at (for the error message).
  std::string find(const std::string& name, std::vector<std::string>* searched = nullptr) const;

  /// Resolves a URDF mesh filename to a path: package:// through find(), file:// to its path,
  /// a relative path against `base_directory`. Throws ModelError (naming the URI, the package and
  /// where it looked) when a package is unknown.
  std::string resolve(const std::string& uri, const std::string& base_directory) const;

 private:
  std::map<std::string, std::vector<std::string>> packages_;
  bool use_ros_package_path_ = true;
};

}  // namespace clearance::model
