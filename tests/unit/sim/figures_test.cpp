// The SVG figures of `clearance sim` read as a paper's: axis ticks at round numbers (a 1-2-5
// step, whole decades on a log axis), the range widened to the ticks around the data.

#include <gtest/gtest.h>

#include <cmath>
#include <regex>
#include <set>
#include <string>
#include <vector>

#include "clearance/sequencer/figures.hpp"

namespace clearance {
namespace {

/// The text of every <text> element of an SVG.
std::set<std::string> texts(const std::string& svg) {
  std::set<std::string> out;
  const std::regex element(">([^<]*)</text>");
  for (auto it = std::sregex_iterator(svg.begin(), svg.end(), element);
       it != std::sregex_iterator(); ++it)
    out.insert((*it)[1].str());
  return out;
}

sequencer::Curve ramp(double x_end, double y_start, double y_end) {
  sequencer::Curve c;
  c.name = "ramp";
  for (int i = 0; i <= 1199; ++i) {
    const double s = i / 1199.0;
    c.x.push_back(s * x_end);
    c.y.push_back(y_start + s * (y_end - y_start));
  }
  return c;
}

TEST(Figures, LinearTicksAreRoundNumbersAroundTheData) {
  // A 6 s run sampled at 200 Hz ends at 5.995 s; distances from 6.4 mm to 55.2 mm.
  const auto labels =
      texts(sequencer::svgPlot("t", "t (s)", "distance (m)", {ramp(5.995, 0.0064, 0.0552)}, false));
  for (const char* x : {"0", "1", "2", "3", "4", "5", "6"})
    EXPECT_TRUE(labels.count(x)) << x;
  for (const char* y : {"0.00", "0.01", "0.02", "0.03", "0.04", "0.05", "0.06"})
    EXPECT_TRUE(labels.count(y)) << y;
  // Nothing of the data's own extent is printed as a tick.
  for (const char* raw : {"5.995", "0.0064", "0.0552", "7"})
    EXPECT_FALSE(labels.count(raw)) << raw;
}

TEST(Figures, LogTicksAreWholeDecades) {
  // Task errors from 1e-12 (a task at its goal) to 4.9.
  sequencer::Curve c = ramp(14.0, 0.0, 1.0);
  for (double& y : c.y)
    y = std::pow(10.0, -12.0 + y * (12.0 + std::log10(4.9)));
  const auto labels = texts(sequencer::svgPlot("t", "t (s)", "|e| (log scale)", {c}, true));
  for (const char* y : {"1e-12", "1e-10", "1e-8", "1e-6", "1e-4", "1e-2", "1e0", "1e2"})
    EXPECT_TRUE(labels.count(y)) << y;
  for (const char* x : {"0", "2", "4", "6", "8", "10", "12", "14"})
    EXPECT_TRUE(labels.count(x)) << x;
  for (const auto& l : labels)
    if (l.rfind("1e", 0) == 0) {
      EXPECT_EQ(l.find('.'), std::string::npos) << "a log tick between decades: " << l;
    }
}

TEST(Figures, AFlatOrEmptyCurveStillGetsAnAxis) {
  // A constant curve (a task held at its error) and a curve of NaN only: no division by zero,
  // finite coordinates everywhere.
  sequencer::Curve flat = ramp(1.0, 0.5, 0.5), none = ramp(1.0, 0.0, 0.0);
  for (double& y : none.y)
    y = std::nan("");
  for (bool log_y : {false, true}) {
    for (const auto& curves :
         {std::vector<sequencer::Curve>{flat, none}, std::vector<sequencer::Curve>{none}}) {
      const std::string svg = sequencer::svgPlot("t", "x", "y", curves, log_y);
      EXPECT_EQ(svg.find("nan"), std::string::npos) << svg.substr(0, 400);
      EXPECT_EQ(svg.find("inf"), std::string::npos) << svg.substr(0, 400);
      EXPECT_LT(svg.size(), 20000u) << "a runaway axis";
    }
  }
}

}  // namespace
}  // namespace clearance
