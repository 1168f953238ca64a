#include "clearance/model/package_paths.hpp"

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

#include "clearance/model/error.hpp"

namespace clearance::model {
namespace fs = std::filesystem;

namespace {

/// The <name> of a package.xml, or empty.
std::string packageXmlName(const fs::path& directory) {
  std::ifstream in(directory / "package.xml");
  if (!in) return {};
  std::stringstream text;
  text << in.rdbuf();
  static const std::regex kName(R"(<name>\s*([^<\s]+)\s*</name>)");
  std::smatch m;
  const std::string s = text.str();
  return std::regex_search(s, m, kName) ? m[1].str() : std::string{};
}

std::string joinList(const std::vector<std::string>& items) {
  std::string out;
  for (const auto& s : items)
    out += (out.empty() ? "" : ", ") + s;
  return out.empty() ? "nowhere" : out;
}

}  // namespace

void PackagePaths::add(const std::string& package, const std::string& directory) {
  packages_[package].push_back(directory);
}

void PackagePaths::addSpec(const std::string& spec) {
  const auto eq = spec.find('=');
  if (eq == std::string::npos || eq == 0 || eq + 1 == spec.size())
    throw ModelError("package path '" + spec + "': expected NAME=DIR");
  add(spec.substr(0, eq), spec.substr(eq + 1));
}

std::string PackagePaths::find(const std::string& name, std::vector<std::string>* searched) const {
  if (auto it = packages_.find(name); it != packages_.end()) {
    for (const auto& dir : it->second) {
      if (searched) searched->push_back(dir);
      if (fs::is_directory(dir)) return dir;
    }
  }
  if (!use_ros_package_path_) return {};
  const char* env = std::getenv("ROS_PACKAGE_PATH");
  if (!env) return {};
  std::stringstream list(env);
  std::string dir;
  while (std::getline(list, dir, ':')) {
    if (dir.empty()) continue;
    const fs::path d(dir);
    if (searched) searched->push_back((d / name).string());
    if (fs::is_directory(d / name)) return (d / name).string();
    if (fs::is_directory(d) && (d.filename() == name || packageXmlName(d) == name))
      return d.string();
  }
  return {};
}

std::string PackagePaths::resolve(const std::string& uri, const std::string& base_directory) const {
  static const std::string kPackage = "package://";
  static const std::string kFile = "file://";
  if (uri.rfind(kPackage, 0) == 0) {
    const std::string rest = uri.substr(kPackage.size());
    const auto slash = rest.find('/');
    const std::string name = rest.substr(0, slash);
    const std::string relative = slash == std::string::npos ? "" : rest.substr(slash + 1);
    std::vector<std::string> searched;
    const std::string dir = find(name, &searched);
    if (dir.empty())
      throw ModelError("unknown package '" + name + "' in '" + uri + "' (searched " +
                       joinList(searched) + "); give --package-path " + name +
                       "=DIR or add its parent to ROS_PACKAGE_PATH");
    return (fs::path(dir) / relative).string();
  }
  if (uri.rfind(kFile, 0) == 0) return uri.substr(kFile.size());
  const fs::path p(uri);
  return p.is_absolute() ? p.string() : (fs::path(base_directory) / p).string();
}

}  // namespace clearance::model
