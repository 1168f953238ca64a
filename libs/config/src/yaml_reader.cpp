#include "clearance/config/yaml_reader.hpp"

#include <cmath>
#include <filesystem>
#include <sstream>

#include "clearance/config/deployment.hpp"
#include "clearance/config/error.hpp"

namespace clearance::config {
namespace fs = std::filesystem;

YamlReader::YamlReader(std::string path)
    : path_(std::move(path)), dir_(fs::absolute(path_).parent_path().string()) {}

void YamlReader::fail(const YAML::Node& node, const std::string& key,
                      const std::string& what) const {
  std::ostringstream msg;
  msg << path_;
  if (node.IsDefined() && node.Mark().line >= 0) msg << ":" << node.Mark().line + 1;
  msg << ": " << key << ": " << what;
  throw ConfigError(msg.str());
}

void YamlReader::onlyKeys(const YAML::Node& map, const std::string& section,
                          const std::set<std::string>& allowed) const {
  if (!map.IsMap()) fail(map, section, "expected a mapping");
  distinctKeys(map, section);
  for (const auto& kv : map) {
    const std::string key = kv.first.as<std::string>();
    if (!allowed.count(key)) {
      std::string list;
      for (const auto& a : allowed)
        list += (list.empty() ? "" : ", ") + a;
      fail(kv.first, section.empty() ? key : section + "." + key,
           "unknown key; expected one of " + list);
    }
  }
}

void YamlReader::distinctKeys(const YAML::Node& map, const std::string& section) const {
  // YAML forbids a key twice in one mapping, but yaml-cpp keeps both and a lookup finds the
  // first: the second would be read as written and ignored.
  std::set<std::string> seen;
  for (const auto& kv : map) {
    const std::string key = kv.first.as<std::string>();
    if (!seen.insert(key).second)
      fail(kv.first, section.empty() ? key : section + "." + key, "appears twice in one mapping");
  }
}

YAML::Node YamlReader::require(const YAML::Node& map, const std::string& key,
                               const std::string& full_key, const std::string& expected) const {
  const YAML::Node node = map[key];
  if (!node) fail(map, full_key, "missing; expected " + expected);
  return node;
}

double YamlReader::number(const YAML::Node& node, const std::string& key) const {
  try {
    const double v = node.as<double>();
    if (!std::isfinite(v)) fail(node, key, "expected a finite number");
    return v;
  } catch (const YAML::Exception&) {
    fail(node, key, "expected a number, got '" + scalarText(node) + "'");
  }
}

double YamlReader::positive(const YAML::Node& node, const std::string& key,
                            const std::string& unit) const {
  const double v = number(node, key);
  if (!(v > 0))
    fail(node, key, "expected a positive number (" + unit + "), got " + scalarText(node));
  return v;
}

double YamlReader::nonNegative(const YAML::Node& node, const std::string& key) const {
  const double v = number(node, key);
  if (v < 0) fail(node, key, "expected a number >= 0, got " + scalarText(node));
  return v;
}

long long YamlReader::integer(const YAML::Node& node, const std::string& key, long long lo,
                              long long hi) const {
  long long v = 0;
  try {
    v = node.as<long long>();
  } catch (const YAML::Exception&) {
    fail(node, key, "expected an integer, got '" + scalarText(node) + "'");
  }
  if (v < lo || v > hi)
    fail(node, key,
         "expected an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "], got " +
             scalarText(node));
  return v;
}

std::string YamlReader::text(const YAML::Node& node, const std::string& key) const {
  if (!node.IsScalar()) fail(node, key, "expected a string, got " + scalarText(node));
  return node.as<std::string>();
}

bool YamlReader::boolean(const YAML::Node& node, const std::string& key) const {
  try {
    return node.as<bool>();
  } catch (const YAML::Exception&) {
    fail(node, key, "expected true or false, got '" + scalarText(node) + "'");
  }
}

std::string YamlReader::pathValue(const YAML::Node& node, const std::string& key) const {
  try {
    return resolveConfigPath(text(node, key), dir_);
  } catch (const ConfigError& e) {
    fail(node, key, e.what());
  }
}

std::pair<std::string, std::string> YamlReader::pattern(const YAML::Node& node,
                                                        const std::string& key) const {
  if (!node.IsSequence() || node.size() != 2)
    fail(node, key, "expected a pair [A, B] of link names, globs or groups");
  return {text(node[0], key), text(node[1], key)};
}

Eigen::Vector3d YamlReader::vector3(const YAML::Node& node, const std::string& key) const {
  if (!node.IsSequence() || node.size() != 3) fail(node, key, "expected [x, y, z]");
  return {number(node[0], key), number(node[1], key), number(node[2], key)};
}

Eigen::VectorXd YamlReader::vector(const YAML::Node& node, const std::string& key, int n) const {
  if (!node.IsSequence() || (n >= 0 && static_cast<int>(node.size()) != n))
    fail(node, key,
         n >= 0 ? "expected a list of " + std::to_string(n) + " numbers"
                : "expected a list of numbers");
  Eigen::VectorXd v(static_cast<Eigen::Index>(node.size()));
  for (std::size_t i = 0; i < node.size(); ++i)
    v[static_cast<Eigen::Index>(i)] = number(node[i], key);
  return v;
}

std::string YamlReader::scalarText(const YAML::Node& node) {
  if (node.IsScalar()) return node.Scalar();
  if (node.IsSequence()) return "a list";
  if (node.IsMap()) return "a mapping";
  return "nothing";
}

YAML::Node YamlReader::loadFile(const std::string& path, const std::string& what) {
  if (!fs::exists(path)) throw ConfigError(what + " '" + path + "': no such file");
  try {
    return YAML::LoadFile(path);
  } catch (const YAML::Exception& e) {
    throw ConfigError(path + ":" + std::to_string(e.mark.line + 1) + ": malformed YAML: " + e.msg);
  }
}

}  // namespace clearance::config
