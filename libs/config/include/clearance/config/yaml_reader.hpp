#pragma once
// Typed reads from a YAML document that report every problem as "FILE:LINE: KEY: what was
// expected", so a user can go straight to the offending value. Used by the deployment file and
// by scenario files.

#include <yaml-cpp/yaml.h>

#include <Eigen/Core>
#include <set>
#include <string>
#include <utility>

namespace clearance::config {

class YamlReader {
 public:
  /// `path` is the file the nodes come from; relative paths in it resolve from its folder.
  explicit YamlReader(std::string path);

  /// Throws ConfigError "FILE:LINE: KEY: WHAT".
  [[noreturn]] void fail(const YAML::Node& node, const std::string& key,
                         const std::string& what) const;
  /// Fails when a key appears twice in `map` (yaml-cpp keeps both; a lookup finds the first).
  void distinctKeys(const YAML::Node& map, const std::string& section) const;
  /// Refuses a key of `map` not in `allowed`, listing the allowed ones, and a key twice.
  void onlyKeys(const YAML::Node& map, const std::string& section,
                const std::set<std::string>& allowed) const;
  /// Fails when `map` has no `key`.
  YAML::Node require(const YAML::Node& map, const std::string& key, const std::string& full_key,
                     const std::string& expected) const;

  double number(const YAML::Node& node, const std::string& key) const;
  double positive(const YAML::Node& node, const std::string& key, const std::string& unit) const;
  double nonNegative(const YAML::Node& node, const std::string& key) const;
  /// An integer in [lo, hi]; "0.5" or "1e20" are refused, not truncated.
  long long integer(const YAML::Node& node, const std::string& key, long long lo,
                    long long hi) const;
  std::string text(const YAML::Node& node, const std::string& key) const;
  bool boolean(const YAML::Node& node, const std::string& key) const;
  /// A path, with ${VAR} and ~/ expanded, resolved from the file's folder.
  std::string pathValue(const YAML::Node& node, const std::string& key) const;
  std::pair<std::string, std::string> pattern(const YAML::Node& node, const std::string& key) const;
  Eigen::Vector3d vector3(const YAML::Node& node, const std::string& key) const;
  /// A list of exactly `n` numbers (n < 0: any length).
  Eigen::VectorXd vector(const YAML::Node& node, const std::string& key, int n) const;

  /// What a node is, for messages: its scalar text, "a list", "a mapping" or "nothing".
  static std::string scalarText(const YAML::Node& node);

  const std::string& path() const { return path_; }
  const std::string& dir() const { return dir_; }

  /// Loads `path`, reporting a missing file or malformed YAML with `what` (e.g. "deployment
  /// file") and the line.
  static YAML::Node loadFile(const std::string& path, const std::string& what);

 private:
  std::string path_;
  std::string dir_;
};

}  // namespace clearance::config
