#pragma once
// The step engine of a scenario: which steps fire at time t, given what the loop observes. The
// same engine runs in `clearance sim` (observing its own controller and proximity) and in the
// sequencer service (observing the controller's status and proximity's frames over DDS), on the
// same clock: the robot's state count times dt.

#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "clearance/sequencer/scenario.hpp"

namespace clearance::sequencer {

/// What a scenario's conditions read, from wherever the loop keeps it.
class ScenarioObserver {
 public:
  virtual ~ScenarioObserver() = default;
  /// The task's error norm; nullopt while no task of that name has run a cycle.
  virtual std::optional<double> taskError(const std::string& name) const = 0;
  /// The pair's latest distance (m); +inf when unknown.
  virtual double pairDistance(const PairRef& pair) const = 0;
};

class ScenarioRunner {
 public:
  explicit ScenarioRunner(const Scenario& scenario);

  /// An external event (`when: {event: NAME}`); it stays raised.
  void raise(const std::string& event);
  /// Fires, in order, the steps whose conditions hold at t (s since the start). A step is armed
  /// once the one before it has fired. Returns the steps fired now.
  std::vector<const Step*> advance(double t, const ScenarioObserver& observer);

  const Scenario& scenario() const { return scenario_; }
  /// Steps fired so far, with their times.
  const std::vector<std::pair<std::string, double>>& reached() const { return reached_; }
  bool allFired() const { return reached_.size() == scenario_.steps.size(); }

 private:
  bool holds(const Condition& c, double t, std::size_t index,
             const ScenarioObserver& observer) const;

  const Scenario& scenario_;
  std::vector<double> fired_;  ///< time each step fired, -1 until then
  std::vector<std::string> raised_;
  std::vector<std::pair<std::string, double>> reached_;
};

}  // namespace clearance::sequencer
