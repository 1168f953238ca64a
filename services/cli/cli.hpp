#pragma once
// The `clearance` command-line tool: a registry of verbs and a small argument parser.
// Each verb lives in its own cmd_<verb>.cpp and registers itself with CLEARANCE_CLI_VERB.

#include <functional>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace clearance::cli {

/// A usage error or bad input: the message names the option or value and what was expected.
/// The tool prints it on stderr and exits with code 2.
class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Parsed `--name value` options and `--flag`s. Options may repeat (`--package-path`).
class Args {
 public:
  /// `flags` lists the options that take no value; every other `--name` takes one.
  Args(const std::vector<std::string>& argv, const std::vector<std::string>& flags,
       const std::vector<std::string>& valued);

  bool flag(const std::string& name) const;
  std::optional<std::string> get(const std::string& name) const;
  /// The value of a required option; throws UsageError naming it when absent.
  std::string require(const std::string& name) const;
  std::vector<std::string> all(const std::string& name) const;
  double number(const std::string& name) const;

 private:
  std::map<std::string, std::vector<std::string>> values_;
  std::vector<std::string> flags_set_;
};

/// `--domain N` when given (the DDS verbs; else CLEARANCE_DOMAIN_ID, else the deployment's).
std::optional<int> domainOption(const Args& args);

/// Parses "v1,v2,..." or "v1 v2 ..." into numbers; throws UsageError naming `what`.
std::vector<double> parseNumberList(const std::string& text, const std::string& what);

using VerbFunction = std::function<int(const std::vector<std::string>& args)>;

struct Verb {
  std::string summary;
  VerbFunction run;
};

std::map<std::string, Verb>& verbRegistry();

struct VerbRegistration {
  VerbRegistration(const std::string& name, const std::string& summary, VerbFunction run) {
    verbRegistry()[name] = Verb{summary, std::move(run)};
  }
};

}  // namespace clearance::cli

#define CLEARANCE_CLI_CONCAT2(a, b) a##b
#define CLEARANCE_CLI_CONCAT(a, b) CLEARANCE_CLI_CONCAT2(a, b)
/// Registers `function` (int(const std::vector<std::string>&)) as `clearance NAME`.
#define CLEARANCE_CLI_VERB(name, summary, function)                                                \
  static const ::clearance::cli::VerbRegistration CLEARANCE_CLI_CONCAT(clearance_verb_, __LINE__)( \
      name, summary, function)
