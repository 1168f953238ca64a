// Figure in the spirit of the paper's Fig. 4: the distance gradient along a path through a
// face-parallel configuration, for the STP-BV and for the polyhedral distance of the same box.
// Box a (10 x 20 x 10 cm) turns by theta about z; box b faces it 30 cm away; at theta = 0 their
// faces are parallel. dδ/dθ = n · (z × p_a) (METHOD.md eq. 1-3 for one revolute joint).
// Writes fig_gradient_continuity.csv and fig_gradient_continuity.svg in the current folder.

#include <Eigen/Geometry>
#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include "clearance/geometry/distance.hpp"
#include "clearance/geometry/shapes.hpp"
#include "clearance/geometry/stpbv_builder.hpp"

namespace {

using namespace clearance::geometry;

struct Sample {
  double theta, stpbv, polyhedral;
};

double gradient(const ConvexShape& a, const ConvexShape& b, double theta, DistanceCache& cache) {
  const Eigen::Isometry3d Ta(Eigen::AngleAxisd(theta, Eigen::Vector3d::UnitZ()));
  const Eigen::Isometry3d Tb(Eigen::Translation3d(0.3, 0.0, 0.0));
  DistanceSettings tight;
  tight.relative_tolerance = 1e-12;
  tight.absolute_tolerance = 1e-14;
  const DistanceResult r = computeDistance(a, Ta, b, Tb, cache, tight);
  return r.normal.dot(Eigen::Vector3d::UnitZ().cross(r.point_a));
}

/// A plain SVG line plot: x = theta (rad), one polyline per series.
void writeSvg(const std::string& path, const std::vector<Sample>& samples) {
  const double w = 640, h = 360, left = 70, right = 20, top = 30, bottom = 50;
  double ymin = 1e9, ymax = -1e9;
  for (const auto& s : samples) {
    ymin = std::min({ymin, s.stpbv, s.polyhedral});
    ymax = std::max({ymax, s.stpbv, s.polyhedral});
  }
  const double pad = 0.1 * (ymax - ymin);
  ymin -= pad;
  ymax += pad;
  const double x0 = samples.front().theta, x1 = samples.back().theta;
  auto X = [&](double x) { return left + (x - x0) / (x1 - x0) * (w - left - right); };
  auto Y = [&](double y) { return top + (ymax - y) / (ymax - ymin) * (h - top - bottom); };
  std::ofstream out(path);
  out << "<svg xmlns='http://www.w3.org/2000/svg' width='" << w << "' height='" << h
      << "' font-family='sans-serif' font-size='12'>\n<rect width='100%' height='100%' "
         "fill='white'/>\n";
  out << "<line x1='" << left << "' y1='" << Y(0) << "' x2='" << w - right << "' y2='" << Y(0)
      << "' stroke='#bbb'/>\n<line x1='" << X(0) << "' y1='" << top << "' x2='" << X(0) << "' y2='"
      << h - bottom << "' stroke='#bbb' stroke-dasharray='4 3'/>\n";
  out << "<rect x='" << left << "' y='" << top << "' width='" << w - left - right << "' height='"
      << h - top - bottom << "' fill='none' stroke='black'/>\n";
  for (int k = 0; k <= 4; ++k) {
    const double x = x0 + k * (x1 - x0) / 4, y = ymin + k * (ymax - ymin) / 4;
    out << "<text x='" << X(x) << "' y='" << h - bottom + 16 << "' text-anchor='middle'>" << x
        << "</text>\n";
    out << "<text x='" << left - 6 << "' y='" << Y(y) + 4 << "' text-anchor='end'>"
        << static_cast<int>(std::lround(y * 1000)) / 1000.0 << "</text>\n";
  }
  out << "<text x='" << (left + w - right) / 2 << "' y='" << h - 12
      << "' text-anchor='middle'>joint angle θ (rad); faces parallel at θ = 0</text>\n";
  out << "<text x='16' y='" << (top + h - bottom) / 2 << "' transform='rotate(-90 16 "
      << (top + h - bottom) / 2 << ")' text-anchor='middle'>dδ/dθ (m/rad)</text>\n";
  const struct {
    const char* colour;
    const char* label;
    double Sample::*value;
  } series[] = {{"#c0392b", "polyhedral distance", &Sample::polyhedral},
                {"#1f5fa8", "STP-BV (r = 5 mm, R = 1 m)", &Sample::stpbv}};
  int row = 0;
  for (const auto& s : series) {
    out << "<polyline fill='none' stroke='" << s.colour << "' stroke-width='2' points='";
    for (const auto& p : samples)
      out << X(p.theta) << "," << Y(p.*(s.value)) << " ";
    out << "'/>\n<text x='" << left + 10 << "' y='" << h - bottom - 28 + 16 * row << "' fill='"
        << s.colour << "'>" << s.label << "</text>\n";
    ++row;
  }
  out << "</svg>\n";
}

}  // namespace

int main() {
  std::vector<Eigen::Vector3d> corners;
  for (int i = 0; i < 8; ++i)
    corners.emplace_back(i & 1 ? 0.05 : -0.05, i & 2 ? 0.1 : -0.1, i & 4 ? 0.05 : -0.05);
  const ConvexPolytope polytope = ConvexPolytope::fromPoints(corners);
  const Box box(0.1, 0.2, 0.1);
  StpBvOptions options;
  options.r = 0.005;
  options.R = 1.0;
  const StpBv stpbv = buildStpBv(corners, options);

  std::vector<Sample> samples;
  DistanceCache stp_cache, poly_cache;
  for (int k = 0; k <= 400; ++k) {
    const double theta = -0.1 + 0.2 * k / 400.0;
    samples.push_back({theta, gradient(stpbv, stpbv, theta, stp_cache),
                       gradient(polytope, box, theta, poly_cache)});
  }
  std::ofstream csv("fig_gradient_continuity.csv");
  csv << "theta_rad,stpbv_gradient_m_per_rad,polyhedral_gradient_m_per_rad\n";
  double stp_jump = 0, poly_jump = 0;
  for (size_t k = 0; k < samples.size(); ++k) {
    csv << samples[k].theta << "," << samples[k].stpbv << "," << samples[k].polyhedral << "\n";
    if (k > 0) {
      stp_jump = std::max(stp_jump, std::abs(samples[k].stpbv - samples[k - 1].stpbv));
      poly_jump = std::max(poly_jump, std::abs(samples[k].polyhedral - samples[k - 1].polyhedral));
    }
  }
  writeSvg("fig_gradient_continuity.svg", samples);
  std::printf(
      "wrote fig_gradient_continuity.{csv,svg}: %zu samples, step %.1e rad; largest jump per "
      "step: STP-BV %.2e, polyhedral %.2e m/rad\n",
      samples.size(), 0.2 / 400.0, stp_jump, poly_jump);
  return 0;
}
