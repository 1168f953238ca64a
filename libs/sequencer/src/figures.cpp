#include "clearance/sequencer/figures.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <limits>
#include <sstream>

#include "clearance/sequencer/simulation.hpp"

namespace clearance::sequencer {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
const char* const kColors[] = {"#1f77b4", "#d62728", "#2ca02c", "#ff7f0e", "#9467bd",
                               "#8c564b", "#e377c2", "#7f7f7f", "#bcbd22", "#17becf"};

/// An axis whose ticks are round numbers: a 1-2-5 step (decades of at least 1 on a log axis)
/// giving about `target` intervals, and the range widened to the ticks around [lo, hi].
struct Axis {
  double lo = 0, hi = 1, step = 1;
  int decimals = 0;  ///< of the tick labels: enough for the step

  Axis(double data_lo, double data_hi, int target, bool whole_steps) {
    if (!(std::isfinite(data_lo) && std::isfinite(data_hi) && data_hi > data_lo)) {
      data_lo = 0.0;  // no finite data to span: a unit axis
      data_hi = 1.0;
    }
    const double raw = (data_hi - data_lo) / target;
    const double magnitude = std::pow(10.0, std::floor(std::log10(raw)));
    const double f = raw / magnitude;
    step = (f <= 1.5 ? 1.0 : f <= 3.0 ? 2.0 : f <= 7.0 ? 5.0 : 10.0) * magnitude;
    if (whole_steps) step = std::max(1.0, std::round(step));
    // The small slack keeps a bound that is already a tick (t = 0, a duration) from moving out.
    lo = std::floor(data_lo / step + 1e-9) * step;
    hi = std::ceil(data_hi / step - 1e-9) * step;
    decimals = std::max(0, static_cast<int>(-std::floor(std::log10(step) + 1e-9)));
  }
  int intervals() const { return static_cast<int>(std::lround((hi - lo) / step)); }
  std::string label(int k, const char* prefix = "") const {
    std::ostringstream out;
    const double v = lo + k * step;
    out << prefix << std::fixed << std::setprecision(decimals)
        << (std::abs(v) < 0.5 * step ? 0.0 : v);
    return out.str();
  }
};

}  // namespace

std::string svgPlot(const std::string& title, const std::string& x_label,
                    const std::string& y_label, const std::vector<Curve>& curves, bool log_y) {
  // The legend's column is as wide as its longest name (about 7 px a character at 12 px), so
  // that pair names are not cut; the plot itself stays 480 px wide.
  std::size_t longest = 0;
  for (const Curve& c : curves)
    longest = std::max(longest, c.name.size());
  const double H = 400, left = 70, top = 36, bottom = 50;
  const double right = std::max(170.0, 16.0 + 7.0 * static_cast<double>(longest));
  const double W = left + 480.0 + right;
  double x0 = 1e300, x1 = -1e300, y0 = 1e300, y1 = -1e300;
  const auto Y = [&](double y) { return log_y ? std::log10(std::max(std::abs(y), 1e-12)) : y; };
  for (const Curve& c : curves)
    for (std::size_t i = 0; i < c.x.size(); ++i) {
      if (!std::isfinite(c.y[i])) continue;
      x0 = std::min(x0, c.x[i]);
      x1 = std::max(x1, c.x[i]);
      y0 = std::min(y0, Y(c.y[i]));
      y1 = std::max(y1, Y(c.y[i]));
    }
  if (!(x1 > x0)) x1 = x0 + 1;
  if (!(y1 > y0)) {
    y0 -= 1;
    y1 += 1;
  }
  const Axis x_axis(x0, x1, 6, false), y_axis(y0, y1, 5, log_y);
  x0 = x_axis.lo;
  x1 = x_axis.hi;
  y0 = y_axis.lo;
  y1 = y_axis.hi;
  const auto px = [&](double x) { return left + (x - x0) / (x1 - x0) * (W - left - right); };
  const auto py = [&](double y) {
    return H - bottom - (Y(y) - y0) / (y1 - y0) * (H - top - bottom);
  };
  std::ostringstream s;
  s << std::setprecision(5);
  s << "<svg xmlns='http://www.w3.org/2000/svg' width='" << W << "' height='" << H
    << "' font-family='sans-serif' font-size='12'>\n<rect width='100%' height='100%' "
       "fill='white'/>\n";
  s << "<text x='" << W / 2 << "' y='20' text-anchor='middle' font-size='14'>" << title
    << "</text>\n";
  s << "<rect x='" << left << "' y='" << top << "' width='" << W - left - right << "' height='"
    << H - top - bottom << "' fill='none' stroke='black'/>\n";
  for (int k = 0; k <= x_axis.intervals(); ++k)
    s << "<text x='" << px(x0 + k * x_axis.step) << "' y='" << H - bottom + 16
      << "' text-anchor='middle'>" << x_axis.label(k) << "</text>\n";
  const int y_intervals = y_axis.intervals();
  for (int k = 0; k <= y_intervals; ++k) {
    const double ypix = H - bottom - k * (H - top - bottom) / y_intervals;
    s << "<text x='" << left - 6 << "' y='" << ypix + 4 << "' text-anchor='end'>"
      << y_axis.label(k, log_y ? "1e" : "") << "</text>\n";
    s << "<line x1='" << left << "' x2='" << W - right << "' y1='" << ypix << "' y2='" << ypix
      << "' stroke='#ddd'/>\n";
  }
  s << "<text x='" << (left + W - right) / 2 << "' y='" << H - 12 << "' text-anchor='middle'>"
    << x_label << "</text>\n";
  s << "<text x='16' y='" << (top + H - bottom) / 2
    << "' text-anchor='middle' transform='rotate(-90 16 " << (top + H - bottom) / 2 << ")'>"
    << y_label << "</text>\n";
  for (std::size_t c = 0; c < curves.size(); ++c) {
    const std::size_t palette_index =
        curves[c].color >= 0 ? static_cast<std::size_t>(curves[c].color) : c;
    const char* color = kColors[palette_index % 10];
    s << "<path fill='none' stroke='" << color << "' stroke-width='1.5'"
      << (curves[c].dashed ? " stroke-dasharray='6 4'" : "") << " d='";
    bool pen = false;
    // At most ~800 points per curve: enough for a 480-pixel-wide plot, and files stay small.
    const std::size_t stride = std::max<std::size_t>(1, curves[c].x.size() / 800);
    for (std::size_t i = 0; i < curves[c].x.size(); i += stride) {
      if (!std::isfinite(curves[c].y[i])) {
        pen = false;
        continue;
      }
      s << (pen ? " L" : " M") << px(curves[c].x[i]) << " " << py(curves[c].y[i]);
      pen = true;
    }
    s << "'/>\n<text x='" << W - right + 8 << "' y='" << top + 14 + 16 * static_cast<double>(c)
      << "' fill='" << color << "'>" << curves[c].name << "</text>\n";
  }
  s << "</svg>\n";
  return s.str();
}

void Series::add(double t, const control::Controller& controller,
                 const control::ProximityInput& fresh, const std::vector<PairRef>& watch,
                 const System& system, const proximity::ProximityData& data, double min_distance,
                 double qdot_norm, double dq_step, const control::StepReport& report) {
  const std::size_t n = figures_.t.size();
  figures_.t.push_back(t);
  figures_.min_distance.push_back(min_distance);
  qdot_norm_.push_back(qdot_norm);
  dq_step_.push_back(dq_step);
  scale_.push_back(report.scale);
  safety_.push_back(control::safetyStateName(report.safety));
  for (int i = 0; i < controller.taskCount(); ++i) {
    auto& v = figures_.task_error[controller.task(i).name()];
    v.resize(n, kNaN);
    v.push_back(controller.task(i).errorNorm());
  }
  if (figures_.velocity_names.empty()) figures_.velocity_names = system.model().velocityNames();
  if (figures_.watch_names.empty())
    for (const PairRef& p : watch) {
      figures_.watch_names.push_back(p.label);
      figures_.watch_distance.emplace_back();
      figures_.watch_activation.push_back(kNaN);
    }
  for (std::size_t w = 0; w < watch.size(); ++w) {
    double d = kNaN;
    const PairRef& p = watch[w];
    const Eigen::VectorXd* g = nullptr;
    if (p.body_b >= 0) {
      const auto& r =
          data.self_pairs[static_cast<std::size_t>(system.selfPair(p.body_a, p.body_b))];
      d = r.distance;
      g = &r.gradient;
      figures_.watch_activation[w] = r.activation_distance;
    } else {
      const int slot = system.setup.obstacles->find(p.obstacle);
      for (int i = 0; i < data.obstacle_pair_count; ++i) {
        const auto& r = data.obstacle_pairs[static_cast<std::size_t>(i)];
        if (r.obstacle == slot && r.body_a == p.body_a) {
          d = r.distance;
          g = &r.gradient;
          figures_.watch_activation[w] = r.activation_distance;
        }
      }
    }
    figures_.watch_distance[w].push_back(d);
    if (w == 0)
      figures_.gradient.emplace_back(g ? std::vector<double>(g->data(), g->data() + g->size())
                                       : std::vector<double>());
  }
  (void)fresh;
}

void Series::write(const std::string& dir, const SimResult& result,
                   const std::vector<std::string>& task_order) const {
  const std::size_t n = figures_.t.size();
  std::ofstream csv(dir + "/timeseries.csv");
  csv << std::setprecision(9) << "time";
  for (const auto& name : task_order)
    csv << ",error:" << name;
  csv << ",min_distance";
  for (const auto& w : figures_.watch_names)
    csv << ",distance:" << w;
  csv << ",qdot_norm,dq_step,scale,safety,event\n";
  std::map<std::size_t, std::string> events;
  for (const auto& tr : result.transitions)
    events[static_cast<std::size_t>(std::llround(tr.t / result.dt))] += tr.event;
  for (std::size_t i = 0; i < n; ++i) {
    csv << figures_.t[i];
    for (const auto& name : task_order) {
      const auto& v = figures_.task_error.at(name);
      csv << ",";
      if (i < v.size() && std::isfinite(v[i])) csv << v[i];
    }
    csv << "," << figures_.min_distance[i];
    for (const auto& w : figures_.watch_distance)
      csv << "," << w[i];
    csv << "," << qdot_norm_[i] << "," << dq_step_[i] << "," << scale_[i] << "," << safety_[i]
        << ",";
    const auto e = events.find(i);
    if (e != events.end()) csv << "\"" << e->second << "\"";
    csv << "\n";
  }
  writeFigures(dir, result.scenario, figures_, task_order);
}

void writeFigures(const std::string& dir, const std::string& scenario, const FigureSeries& s,
                  const std::vector<std::string>& task_order) {
  const std::size_t n = s.t.size();
  const std::vector<double>& t = s.t;
  std::vector<Curve> distances;
  distances.push_back({"min over pairs", t, s.min_distance});
  for (std::size_t w = 0; w < s.watch_names.size(); ++w)
    distances.push_back({s.watch_names[w], t, s.watch_distance[w]});
  // Each watched pair's activation distance, dashed in its colour: where it is held (eq. 14).
  for (std::size_t w = 0; w < s.watch_activation.size() && w < s.watch_names.size(); ++w)
    if (std::isfinite(s.watch_activation[w]) && !t.empty())
      distances.push_back({"α " + s.watch_names[w],
                           {t.front(), t.back()},
                           {s.watch_activation[w], s.watch_activation[w]},
                           true,
                           static_cast<int>(w + 1)});
  std::ofstream(dir + "/distances.svg")
      << svgPlot(scenario + ": distances", "t (s)", "distance (m)", distances);
  std::vector<Curve> errors;
  for (const auto& name : task_order) {
    const auto it = s.task_error.find(name);
    std::vector<double> v = it != s.task_error.end() ? it->second : std::vector<double>();
    v.resize(n, kNaN);
    errors.push_back({name, t, v});
  }
  std::ofstream(dir + "/errors.svg")
      << svgPlot(scenario + ": task errors", "t (s)", "|e| (log scale)", errors, true);
  const std::vector<std::vector<double>>& gradient = s.gradient;
  if (!gradient.empty() && !s.watch_names.empty()) {
    std::ofstream g(dir + "/gradients.csv");
    g << std::setprecision(9);
    std::size_t nv = 0;
    for (const auto& row : gradient)
      nv = std::max(nv, row.size());
    g << "time";
    for (std::size_t c = 0; c < nv; ++c)
      g << ",v" << c;
    g << "\n";
    std::vector<double> peak(nv, 0.0);
    for (std::size_t i = 0; i < n && i < gradient.size(); ++i) {
      g << t[i];
      for (std::size_t c = 0; c < nv; ++c) {
        const double v = c < gradient[i].size() ? gradient[i][c] : 0.0;
        g << "," << v;
        peak[c] = std::max(peak[c], std::abs(v));
      }
      g << "\n";
    }
    // The components that move most (the paper plots the right arm's).
    std::vector<std::size_t> order(nv);
    for (std::size_t c = 0; c < nv; ++c)
      order[c] = c;
    std::sort(order.begin(), order.end(),
              [&](std::size_t a, std::size_t b) { return peak[a] > peak[b]; });
    std::vector<Curve> curves;
    for (std::size_t k = 0; k < std::min<std::size_t>(8, nv); ++k) {
      Curve c{order[k] < s.velocity_names.size() ? s.velocity_names[order[k]]
                                                 : "v" + std::to_string(order[k]),
              t,
              {}};
      for (std::size_t i = 0; i < n; ++i)
        c.y.push_back(i < gradient.size() && order[k] < gradient[i].size() ? gradient[i][order[k]]
                                                                           : kNaN);
      curves.push_back(std::move(c));
    }
    std::ofstream(dir + "/gradients.svg") << svgPlot(scenario + ": gradient of " + s.watch_names[0],
                                                     "t (s)", "dδ/dq (m/rad)", curves);
  }
}

}  // namespace clearance::sequencer
