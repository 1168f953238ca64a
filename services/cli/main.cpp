// `clearance <verb> [options]`: dispatches to the verbs registered in cmd_*.cpp.
// Exit codes: 0 success, 1 a run-time failure, 2 bad usage or bad input (the message says which).

#include <cmath>
#include <cstdlib>
#include <iostream>
#include <sstream>

#include "cli.hpp"

namespace clearance::cli {

std::map<std::string, Verb>& verbRegistry() {
  static std::map<std::string, Verb> registry;
  return registry;
}

Args::Args(const std::vector<std::string>& argv, const std::vector<std::string>& flags,
           const std::vector<std::string>& valued) {
  auto known = [](const std::vector<std::string>& list, const std::string& name) {
    for (const auto& s : list)
      if (s == name) return true;
    return false;
  };
  for (size_t i = 0; i < argv.size(); ++i) {
    const std::string& a = argv[i];
    if (a.rfind("--", 0) != 0)
      throw UsageError("unexpected argument '" + a + "' (options start with --)");
    std::string name = a.substr(2);
    std::optional<std::string> inline_value;
    if (auto eq = name.find('='); eq != std::string::npos) {
      inline_value = name.substr(eq + 1);
      name = name.substr(0, eq);
    }
    if (known(flags, name)) {
      if (inline_value) throw UsageError("option --" + name + " takes no value");
      flags_set_.push_back(name);
    } else if (known(valued, name)) {
      if (inline_value) {
        values_[name].push_back(*inline_value);
      } else {
        // A value never starts with "--": `--urdf --json` is a missing value, not a file "--json".
        if (i + 1 >= argv.size() || argv[i + 1].rfind("--", 0) == 0)
          throw UsageError("option --" + name + " expects a value");
        values_[name].push_back(argv[++i]);
      }
    } else {
      throw UsageError("unknown option --" + name);
    }
  }
}

bool Args::flag(const std::string& name) const {
  for (const auto& f : flags_set_)
    if (f == name) return true;
  return false;
}

std::optional<std::string> Args::get(const std::string& name) const {
  auto it = values_.find(name);
  if (it == values_.end() || it->second.empty()) return std::nullopt;
  if (it->second.size() > 1) throw UsageError("option --" + name + " given more than once");
  return it->second.front();
}

std::string Args::require(const std::string& name) const {
  auto v = get(name);
  if (!v) throw UsageError("missing required option --" + name);
  return *v;
}

std::vector<std::string> Args::all(const std::string& name) const {
  auto it = values_.find(name);
  return it == values_.end() ? std::vector<std::string>{} : it->second;
}

double Args::number(const std::string& name) const {
  const std::string text = require(name);
  auto values = parseNumberList(text, "--" + name);
  if (values.size() != 1)
    throw UsageError("option --" + name + " expects one number, got '" + text + "'");
  return values.front();
}

std::optional<int> domainOption(const Args& args) {
  if (!args.get("domain")) return std::nullopt;
  const double d = args.number("domain");
  if (d != static_cast<int>(d)) throw UsageError("--domain: expected an integer 0..232");
  return static_cast<int>(d);
}

std::vector<double> parseNumberList(const std::string& text, const std::string& what) {
  std::vector<double> out;
  std::string token;
  std::string normalized = text;
  for (char& c : normalized)
    if (c == ',') c = ' ';
  std::istringstream in(normalized);
  while (in >> token) {
    char* end = nullptr;
    const double v = std::strtod(token.c_str(), &end);
    const std::string where = what + " value #" + std::to_string(out.size()) + " '" + token + "'";
    if (end == token.c_str() || *end != '\0') throw UsageError(where + " is not a number");
    if (!std::isfinite(v)) throw UsageError(where + " is not a finite number");
    out.push_back(v);
  }
  return out;
}

}  // namespace clearance::cli

namespace {
void printUsage(std::ostream& out) {
  out << "usage: clearance <verb> [options]\n\nverbs:\n";
  for (const auto& [name, verb] : clearance::cli::verbRegistry())
    out << "  " << name << std::string(name.size() < 12 ? 12 - name.size() : 1, ' ') << verb.summary
        << "\n";
}
}  // namespace

int main(int argc, char** argv) {
  if (argc < 2 || std::string(argv[1]) == "--help" || std::string(argv[1]) == "help") {
    printUsage(argc < 2 ? std::cerr : std::cout);
    return argc < 2 ? 2 : 0;
  }
  const std::string verb = argv[1];
  auto& registry = clearance::cli::verbRegistry();
  auto it = registry.find(verb);
  if (it == registry.end()) {
    std::cerr << "clearance: unknown verb '" << verb << "'\n";
    printUsage(std::cerr);
    return 2;
  }
  std::vector<std::string> args(argv + 2, argv + argc);
  try {
    return it->second.run(args);
  } catch (const clearance::cli::UsageError& e) {
    std::cerr << "clearance " << verb << ": " << e.what() << "\n";
    return 2;
  } catch (const std::invalid_argument& e) {
    // Library errors about bad input (files, fields, values) derive from invalid_argument.
    std::cerr << "clearance " << verb << ": " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "clearance " << verb << ": " << e.what() << "\n";
    return 1;
  }
}
