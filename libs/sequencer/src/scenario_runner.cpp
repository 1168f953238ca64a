#include "clearance/sequencer/scenario_runner.hpp"

#include <algorithm>

namespace clearance::sequencer {

ScenarioRunner::ScenarioRunner(const Scenario& scenario)
    : scenario_(scenario), fired_(scenario.steps.size(), -1.0) {}

void ScenarioRunner::raise(const std::string& event) {
  if (std::find(raised_.begin(), raised_.end(), event) == raised_.end()) raised_.push_back(event);
}

bool ScenarioRunner::holds(const Condition& c, double t, std::size_t index,
                           const ScenarioObserver& observer) const {
  // 1e-12 s: times are step counts times dt, so a step at 0.2 s fires at the 40th cycle.
  switch (c.kind) {
    case Condition::Kind::Time:
      return t >= c.value - 1e-12;
    case Condition::Kind::After:
      for (std::size_t i = 0; i < index; ++i)
        if (scenario_.steps[i].name == c.name && fired_[i] >= 0)
          return t >= fired_[i] + c.value - 1e-12;
      return false;
    case Condition::Kind::ErrorBelow: {
      const auto error = observer.taskError(c.name);
      return error && *error < c.value;
    }
    case Condition::Kind::DistanceBelow:
      return observer.pairDistance(c.pair) < c.value;
    case Condition::Kind::Event:
      return std::find(raised_.begin(), raised_.end(), c.name) != raised_.end();
  }
  return false;
}

std::vector<const Step*> ScenarioRunner::advance(double t, const ScenarioObserver& observer) {
  std::vector<const Step*> fired;
  for (std::size_t i = 0; i < scenario_.steps.size(); ++i) {
    if (fired_[i] >= 0) continue;
    if (i > 0 && fired_[i - 1] < 0) break;
    if (!holds(scenario_.steps[i].when, t, i, observer)) break;
    fired_[i] = t;
    reached_.emplace_back(scenario_.steps[i].name, t);
    fired.push_back(&scenario_.steps[i]);
  }
  return fired;
}

}  // namespace clearance::sequencer
