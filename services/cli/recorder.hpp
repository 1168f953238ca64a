#pragma once
// `clearance launch --record DIR`: a DDS participant beside the four services that records the
// run (robot states, proximity frames, commands, the controller's status, health) and writes the
// same summary.json keys as `clearance sim` (one writer: sequencer::summaryJson), plus latency_us,
// deadline_misses and a histogram of the proximity lag, a timeseries.csv and sim's figures
// (sequencer::writeFigures).

#include <map>
#include <memory>
#include <string>
#include <vector>

#include "launcher.hpp"

namespace clearance::cli {

class Recorder {
 public:
  Recorder(const LaunchOptions& options, const std::string& out_dir);
  ~Recorder();
  /// Takes what arrived; call often.
  void poll();
  /// The sequencer reported its scenario done.
  bool scenarioDone() const;
  /// Writes the files; `sequencer_log` gives the steps reached. Returns the scenario's success.
  bool finish(const std::string& sequencer_log);
  std::string summaryText() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace clearance::cli
