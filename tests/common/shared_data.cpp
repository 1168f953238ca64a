#include "shared_data.hpp"

#include <sys/wait.h>
#include <array>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <random>
#include <sstream>
#include <vector>

namespace clearance::testing {
namespace fs = std::filesystem;

std::optional<std::string> sharedDir() {
  if (const char* env = std::getenv("CLEARANCE_SHARED"); env && *env) {
    if (fs::is_directory(env)) return fs::canonical(env).string();
    return std::nullopt;
  }
  if (fs::is_directory(CLEARANCE_DEFAULT_SHARED))
    return fs::canonical(CLEARANCE_DEFAULT_SHARED).string();
  return std::nullopt;
}

std::optional<std::string> sharedFile(const std::string& relative) {
  auto dir = sharedDir();
  if (!dir) return std::nullopt;
  fs::path p = fs::path(*dir) / relative;
  if (!fs::exists(p)) return std::nullopt;
  return p.string();
}

std::string readTextFile(const std::string& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

std::string sourceDir() {
  return CLEARANCE_SOURCE_DIR;
}

std::string makeTempDir(const std::string& tag) {
  std::random_device rd;
  fs::path p = fs::temp_directory_path() / ("clearance-" + tag + "-" + std::to_string(rd()));
  fs::create_directories(p);
  return p.string();
}

CommandResult runCommand(const std::string& command, bool merge_stderr) {
  CommandResult result;
  const std::string full = merge_stderr ? command + " 2>&1" : command;
  FILE* pipe = popen(full.c_str(), "r");
  if (!pipe) return result;
  std::array<char, 4096> buffer{};
  size_t n = 0;
  while ((n = fread(buffer.data(), 1, buffer.size(), pipe)) > 0)
    result.output.append(buffer.data(), n);
  const int status = pclose(pipe);
  result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return result;
}

std::string cliPath() {
  const char* env = std::getenv("CLEARANCE_CLI");
  return env ? env : "clearance";
}

std::vector<std::map<std::string, std::string>> readCsv(const std::string& path) {
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);
  std::vector<std::string> header;
  std::stringstream hs(line);
  for (std::string cell; std::getline(hs, cell, ',');)
    header.push_back(cell);
  std::vector<std::map<std::string, std::string>> rows;
  while (std::getline(in, line)) {
    std::stringstream ls(line);
    std::map<std::string, std::string> row;
    std::size_t i = 0;
    for (std::string cell; std::getline(ls, cell, ',') && i < header.size(); ++i)
      row[header[i]] = cell;
    rows.push_back(row);
  }
  return rows;
}

}  // namespace clearance::testing
