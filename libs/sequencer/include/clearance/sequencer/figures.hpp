#pragma once
// The series a simulation records and the files drawn from them: timeseries.csv, and SVG figures
// of the distances over time, the gradient components over time (the paper's Fig. 3-4) and the
// task errors.

#include <map>
#include <string>
#include <vector>

#include "clearance/control/controller.hpp"
#include "clearance/proximity/proximity_engine.hpp"
#include "clearance/sequencer/scenario.hpp"

namespace clearance::sequencer {

struct SimResult;

struct Curve {
  std::string name;
  std::vector<double> x, y;
  bool dashed = false;
  int color = -1;  ///< index into the palette; -1: the curve's position
};

/// An SVG line plot of the curves (NaN points break a line). `log_y` plots log10|y|.
std::string svgPlot(const std::string& title, const std::string& x_label,
                    const std::string& y_label, const std::vector<Curve>& curves,
                    bool log_y = false);

/// What the figures are drawn from, by step: `clearance sim` records it (Series) and so does
/// the distributed run's recorder (`clearance launch --record`), from the topics.
struct FigureSeries {
  std::vector<double> t;             ///< s, scenario time
  std::vector<double> min_distance;  ///< m, over the exact pairs (NaN: no frame)
  std::vector<std::string> watch_names;
  std::vector<std::vector<double>> watch_distance;  ///< by watched pair, then by step
  std::vector<double> watch_activation;  ///< by watched pair: its activation α (m); NaN: unknown
  std::vector<std::vector<double>> gradient;  ///< by step: the first watched pair's ∂δ/∂q (m/rad)
  /// The velocity slots' names (model::Model::velocityNames), for the gradient's legend; empty:
  /// "v<slot>".
  std::vector<std::string> velocity_names;
  std::map<std::string, std::vector<double>> task_error;  ///< by task, then by step (NaN: absent)
};

/// DIR/distances.svg (each watched pair with its α dashed), DIR/errors.svg (the tasks in
/// `task_order`) and, when a pair is watched,
/// DIR/gradients.csv and DIR/gradients.svg (the 8 components that move most: Fig. 3-4).
void writeFigures(const std::string& dir, const std::string& scenario, const FigureSeries& s,
                  const std::vector<std::string>& task_order);

class Series {
 public:
  void add(double t, const control::Controller& controller, const control::ProximityInput& fresh,
           const std::vector<PairRef>& watch, const System& system,
           const proximity::ProximityData& data, double min_distance, double qdot_norm,
           double dq_step, const control::StepReport& report);
  /// timeseries.csv, gradients.csv, distances.svg, gradients.svg, errors.svg.
  void write(const std::string& dir, const SimResult& result,
             const std::vector<std::string>& task_order) const;

 private:
  FigureSeries figures_;  ///< what the figures are drawn from
  std::vector<double> qdot_norm_;
  std::vector<double> dq_step_;  ///< ‖q̇_k − q̇_{k−1}‖∞ (rad/s)
  std::vector<double> scale_;    ///< the velocity-limit scaling of the step (1: none)
  std::vector<std::string> safety_;
};

}  // namespace clearance::sequencer
