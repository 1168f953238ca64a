// Reading and writing the reference library's formats (../shared/data/sch/README.md).

#include "clearance/geometry/sch_io.hpp"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <set>
#include <sstream>
#include <string>

#include "clearance/geometry/error.hpp"

namespace clearance::geometry {
namespace {

/// Whitespace-separated tokens of a text file with their line numbers, for error messages that
/// say where and what was expected.
class Tokens {
 public:
  explicit Tokens(const std::string& path) : path_(path) {
    std::ifstream in(path);
    if (!in) throw GeometryError(path + ": cannot open the file for reading");
    std::string line;
    int number = 0;
    while (std::getline(in, line)) {
      ++number;
      lines_.push_back(line);
      std::istringstream words(line);
      std::string word;
      while (words >> word)
        tokens_.push_back({word, number});
    }
  }

  bool done() const { return next_ >= tokens_.size(); }
  int line() const { return done() ? static_cast<int>(lines_.size()) : tokens_[next_].line; }
  const std::vector<std::string>& lines() const { return lines_; }
  std::size_t position() const { return next_; }
  void seek(std::size_t position) { next_ = position; }

  [[noreturn]] void fail(const std::string& expected) const {
    const std::string got = done() ? "the end of the file" : "'" + tokens_[next_].text + "'";
    throw GeometryError(path_ + ":" + std::to_string(line()) + ": expected " + expected + ", got " +
                        got);
  }

  double number(const std::string& what) {
    if (done()) fail(what);
    const std::string& text = tokens_[next_].text;
    char* end = nullptr;
    errno = 0;
    const double value = std::strtod(text.c_str(), &end);
    if (end == text.c_str() || *end != '\0' || !std::isfinite(value))
      fail(what + " (a finite number)");
    ++next_;
    return value;
  }

  long integer(const std::string& what, long min_value) {
    if (done()) fail(what);
    const std::string& text = tokens_[next_].text;
    char* end = nullptr;
    const long value = std::strtol(text.c_str(), &end, 10);
    if (end == text.c_str() || *end != '\0' || value < min_value)
      fail(what + " (an integer >= " + std::to_string(min_value) + ")");
    ++next_;
    return value;
  }

  Eigen::Vector3d vector(const std::string& what) {
    const double x = number(what + " x");
    const double y = number(what + " y");
    const double z = number(what + " z");
    return {x, y, z};
  }

 private:
  struct Token {
    std::string text;
    int line;
  };
  std::string path_;
  std::vector<std::string> lines_;
  std::vector<Token> tokens_;
  std::size_t next_ = 0;
};

StpBvConeLimit readCone(Tokens& in, const std::string& what) {
  StpBvConeLimit cone;
  cone.neighbour = static_cast<int>(in.integer(what + " neighbour id", 0));
  cone.cos_angle = in.number(what + " cos(half-angle)");
  cone.axis = in.vector(what + " axis");
  return cone;
}

StpBvPlaneLimit readPlane(Tokens& in, const std::string& what) {
  StpBvPlaneLimit plane;
  plane.neighbour = static_cast<int>(in.integer(what + " neighbour id", 0));
  plane.normal = in.vector(what + " normal");
  return plane;
}

/// 17 significant digits: every double reads back to itself.
void put(std::ostream& out, double value) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.17g", value);
  out << buffer;
}

void put(std::ostream& out, const Eigen::Vector3d& v) {
  put(out, v.x());
  out << ' ';
  put(out, v.y());
  out << ' ';
  put(out, v.z());
}

}  // namespace

StpBvDescription readStpBvDescription(const std::string& path) {
  Tokens in(path);
  StpBvDescription d;
  d.r = in.number("the small radius r");
  d.R = in.number("the big radius R");
  const long small_count = in.integer("the number of small spheres", 0);
  for (long s = 0; s < small_count; ++s) {
    const std::string what = "small sphere " + std::to_string(s);
    StpBvSmallSphere small;
    small.radius = in.number(what + " radius");
    small.center = in.vector(what + " centre");
    const long cones = in.integer(what + " number of cone limits", 0);
    for (long k = 0; k < cones; ++k)
      small.cones.push_back(readCone(in, what + " cone " + std::to_string(k)));
    d.small_spheres.push_back(std::move(small));
  }
  const long big_count = in.integer("the number of big spheres", 0);
  for (long b = 0; b < big_count; ++b) {
    const std::string what = "big sphere " + std::to_string(b);
    StpBvBigSphere big;
    big.radius = in.number(what + " radius");
    big.center = in.vector(what + " centre");
    for (int k = 0; k < 3; ++k)
      big.vertices[static_cast<std::size_t>(k)] = in.vector(what + " vertex " + std::to_string(k));
    for (int k = 0; k < 3; ++k)
      big.planes[static_cast<std::size_t>(k)] = readPlane(in, what + " plane " + std::to_string(k));
    d.big_spheres.push_back(big);
  }
  const long torus_count = in.integer("the number of tori", 0);
  for (long t = 0; t < torus_count; ++t) {
    const std::string what = "torus " + std::to_string(t);
    StpBvTorus torus;
    const long real = in.integer(what + " isReal flag", 0);
    if (real > 1) in.fail(what + " isReal flag (0 or 1)");
    torus.real = real == 1;
    torus.circle_radius = in.number(what + " circle radius");
    torus.sphere_radius = in.number(what + " sphere radius");
    torus.center = in.vector(what + " circle centre");
    torus.axis = in.vector(what + " axis");
    torus.cones[0] = readCone(in, what + " cone 1");
    torus.cones[1] = readCone(in, what + " cone 2");
    torus.planes[0] = readPlane(in, what + " plane 1");
    torus.planes[1] = readPlane(in, what + " plane 2");
    d.tori.push_back(torus);
  }
  if (!in.done()) in.fail("the end of the file after " + std::to_string(torus_count) + " tori");
  return d;
}

StpBv readStpBvText(const std::string& path) {
  StpBvDescription d = readStpBvDescription(path);
  try {
    return StpBv(std::move(d));
  } catch (const GeometryError& e) {
    throw GeometryError(path + ": " + e.what());
  }
}

void writeStpBvText(const StpBvDescription& d, const std::string& path) {
  std::ostringstream out;
  put(out, d.r);
  out << ' ';
  put(out, d.R);
  out << "\n" << d.small_spheres.size() << "\n";
  for (const auto& s : d.small_spheres) {
    put(out, s.radius);
    out << ' ';
    put(out, s.center);
    out << "\n" << s.cones.size() << "\n";
    for (const auto& c : s.cones) {
      out << c.neighbour << ' ';
      put(out, c.cos_angle);
      out << ' ';
      put(out, c.axis);
      out << "\n";
    }
  }
  out << d.big_spheres.size() << "\n";
  for (const auto& b : d.big_spheres) {
    put(out, b.radius);
    out << ' ';
    put(out, b.center);
    out << "\n";
    for (int k = 0; k < 3; ++k) {
      put(out, b.vertices[static_cast<std::size_t>(k)]);
      out << (k < 2 ? ' ' : '\n');
    }
    for (const auto& p : b.planes) {
      out << p.neighbour << ' ';
      put(out, p.normal);
      out << "\n";
    }
  }
  out << d.tori.size() << "\n";
  for (const auto& t : d.tori) {
    out << (t.real ? 1 : 0) << "\n";
    put(out, t.circle_radius);
    out << ' ';
    put(out, t.sphere_radius);
    out << ' ';
    put(out, t.center);
    out << ' ';
    put(out, t.axis);
    out << "\n";
    for (const auto& c : t.cones) {
      out << c.neighbour << ' ';
      put(out, c.cos_angle);
      out << ' ';
      put(out, c.axis);
      out << "\n";
    }
    for (const auto& p : t.planes) {
      out << p.neighbour << ' ';
      put(out, p.normal);
      out << "\n";
    }
  }
  std::ofstream file(path, std::ios::binary | std::ios::trunc);
  if (!file) throw GeometryError(path + ": cannot open the file for writing");
  file << out.str();
  file.close();
  if (!file) throw GeometryError(path + ": writing failed");
}

void writeStpBvText(const StpBv& stpbv, const std::string& path) {
  writeStpBvText(stpbv.description(), path);
}

std::vector<Eigen::Vector3d> readPolyhedronPoints(const std::string& path) {
  Tokens in(path);
  const long dimension = in.integer("the dimension (3)", 3);
  if (dimension != 3) in.fail("the dimension 3");
  const long point_count = in.integer("the number of points", 1);
  const long facet_count = in.integer("the number of facets", 0);
  in.integer("the number of ridges", 0);
  std::vector<Eigen::Vector3d> points;
  points.reserve(static_cast<std::size_t>(point_count));
  for (long i = 0; i < point_count; ++i)
    points.push_back(in.vector("point " + std::to_string(i)));

  std::vector<bool> used(points.size(), false);
  auto use = [&](long index, int line) {
    if (index < 0 || index >= point_count)
      throw GeometryError(path + ":" + std::to_string(line) + ": facet vertex " +
                          std::to_string(index) + " is not a point index in [0, " +
                          std::to_string(point_count) + ")");
    used[static_cast<std::size_t>(index)] = true;
  };
  // Facet index lines "3 i j k" follow the points in both kinds of file that have them.
  bool index_lines = false;
  if (facet_count > 0 && !in.done()) {
    const std::size_t start = in.position();
    char* end = nullptr;
    const std::string& first_line = in.lines()[static_cast<std::size_t>(in.line() - 1)];
    const long count = std::strtol(first_line.c_str(), &end, 10);
    index_lines =
        end != first_line.c_str() && count == 3 && first_line.find(':') == std::string::npos;
    in.seek(start);
  }
  if (index_lines) {
    for (long f = 0; f < facet_count; ++f) {
      const std::string what = "facet " + std::to_string(f);
      const long count = in.integer(what + " vertex count (3)", 3);
      if (count != 3) in.fail(what + " vertex count 3 (a triangulated hull)");
      for (int k = 0; k < 3; ++k) {
        const int line = in.line();
        use(in.integer(what + " vertex index", 0), line);
      }
    }
  } else {
    // Facet blocks: "- vertices: p41 (v24) p6 (v13) p5 (v7)" (also "p41(v24)").
    int facets = 0;
    const auto& lines = in.lines();
    for (std::size_t l = 0; l < lines.size(); ++l) {
      const std::size_t key = lines[l].find("vertices:");
      if (key == std::string::npos) continue;
      ++facets;
      std::istringstream words(lines[l].substr(key + 9));
      std::string word;
      while (words >> word) {
        if (word.size() < 2 || word[0] != 'p') continue;
        char* end = nullptr;
        const long index = std::strtol(word.c_str() + 1, &end, 10);
        if (end == word.c_str() + 1)
          throw GeometryError(path + ":" + std::to_string(l + 1) +
                              ": expected a point id pN, got '" + word + "'");
        use(index, static_cast<int>(l + 1));
      }
    }
    if (facets == 0)
      throw GeometryError(
          path + ":" + std::to_string(in.line()) +
          ": expected facets, as '3 i j k' lines or '- vertices: pA (vX) ...' blocks");
  }
  std::vector<Eigen::Vector3d> vertices;
  for (std::size_t i = 0; i < points.size(); ++i)
    if (used[i]) vertices.push_back(points[i]);
  if (vertices.empty()) throw GeometryError(path + ": no facet references a point");
  return vertices;
}

std::vector<Eigen::Vector3d> readPointsText(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw GeometryError(path + ": cannot open the file for reading");
  std::vector<Eigen::Vector3d> points;
  std::string line;
  int number = 0;
  while (std::getline(in, line)) {
    ++number;
    const std::size_t first = line.find_first_not_of(" \t\r");
    if (first == std::string::npos || line[first] == '#') continue;
    std::istringstream words(line);
    double x = 0.0;
    double y = 0.0;
    double z = 0.0;
    std::string extra;
    if (!(words >> x >> y >> z) || (words >> extra) || !std::isfinite(x) || !std::isfinite(y) ||
        !std::isfinite(z))
      throw GeometryError(path + ":" + std::to_string(number) +
                          ": expected 'x y z' (three finite numbers), got '" + line + "'");
    points.emplace_back(x, y, z);
  }
  if (points.empty()) throw GeometryError(path + ": no points (expected 'x y z' lines)");
  return points;
}

}  // namespace clearance::geometry
