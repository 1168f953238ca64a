#pragma once
// Where tests find ../shared (robot models, reference STP-BVs) and the CLI binary.

#include <optional>
#include <map>
#include <string>
#include <vector>

namespace clearance::testing {

/// The shared data folder: $CLEARANCE_SHARED, else ../shared beside the checkout. Empty when
/// neither exists.
std::optional<std::string> sharedDir();

/// The path of a file under the shared folder, or nullopt when the folder or file is absent.
std::optional<std::string> sharedFile(const std::string& relative);

/// The whole content of a text file ("" when it cannot be read).
std::string readTextFile(const std::string& path);

/// The source tree (for config/ files shipped in the repository).
std::string sourceDir();

/// A fresh empty temporary folder for one test.
std::string makeTempDir(const std::string& tag);

/// Runs a command through the shell; returns its exit status and captures stdout (and stderr
/// when `merge_stderr`).
struct CommandResult {
  int exit_code = -1;
  std::string output;
};
CommandResult runCommand(const std::string& command, bool merge_stderr = false);

/// The `clearance` CLI binary, from $CLEARANCE_CLI (set by CTest).
std::string cliPath();

/// A CSV file with a header line (timeseries.csv): one map column -> cell per row.
std::vector<std::map<std::string, std::string>> readCsv(const std::string& path);

}  // namespace clearance::testing

/// Skips the current test, saying why, when a shared file is absent.
#define CLEARANCE_REQUIRE_SHARED(var, rel)                           \
  const auto var##_opt = ::clearance::testing::sharedFile(rel);      \
  if (!var##_opt)                                                    \
    GTEST_SKIP() << "shared data not found (" << (rel)               \
                 << "); set CLEARANCE_SHARED to the shared/ folder"; \
  const std::string var = *var##_opt
