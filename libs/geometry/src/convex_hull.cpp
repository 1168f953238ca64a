// Convex hulls with qhull's reentrant C API (libqhull_r), option "Qt" (triangulated output).
//
// qhull needs full-dimensional input, so the rank of the point set is measured first (an SVD of
// the centred points) and flat input (a plane, a line, a point) is handled here without qhull:
// the extreme points of the 2D/1D set are returned with volume 0.

#include "clearance/geometry/convex_hull.hpp"

#include <Eigen/Geometry>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <numeric>
#include <string>

#include "clearance/geometry/error.hpp"

extern "C" {
#include <libqhull_r/qhull_ra.h>
}

namespace clearance::geometry {
namespace {

/// A singular value of the centred points below this fraction of the largest one counts as zero:
/// the set is flat in that direction. 1e-10 is far below any mesh's thickness (a 1 m body flat to
/// 0.1 nm) and far above the rounding of the SVD (1e-16 relative).
constexpr double kFlatRelativeTolerance = 1e-10;

/// Singular values below this fraction of the coordinates' magnitude (times sqrt(n)) are rounding
/// noise of the centring (repeated points do not centre to exactly 0).
constexpr double kRoundingRelativeTolerance = 1e-13;

/// A 2D cross product below this fraction of the squared extent counts as collinear (the planar
/// hull keeps only strict corners).
constexpr double kCollinearRelativeTolerance = 1e-14;

/// Captures what qhull prints on its error stream, so that a failure can be reported with
/// qhull's own message.
class CapturedStream {
 public:
  CapturedStream() { stream_ = open_memstream(&buffer_, &size_); }
  ~CapturedStream() {
    if (stream_ != nullptr) std::fclose(stream_);
    std::free(buffer_);
  }
  CapturedStream(const CapturedStream&) = delete;
  CapturedStream& operator=(const CapturedStream&) = delete;

  FILE* file() const { return stream_; }
  std::string text() {
    if (stream_ == nullptr) return {};
    std::fflush(stream_);
    return std::string(buffer_, size_);
  }

 private:
  char* buffer_ = nullptr;
  std::size_t size_ = 0;
  FILE* stream_ = nullptr;
};

/// Volume and area of a closed triangulated surface (divergence theorem), m^3 and m^2.
void measure(ConvexHull& hull) {
  double volume6 = 0.0;
  double area2 = 0.0;
  for (const auto& t : hull.triangles) {
    const Eigen::Vector3d& a = hull.vertices[static_cast<std::size_t>(t[0])];
    const Eigen::Vector3d& b = hull.vertices[static_cast<std::size_t>(t[1])];
    const Eigen::Vector3d& c = hull.vertices[static_cast<std::size_t>(t[2])];
    volume6 += a.dot(b.cross(c));
    area2 += (b - a).cross(c - a).norm();
  }
  hull.volume = std::max(0.0, volume6 / 6.0);
  hull.area = area2 / 2.0;
}

/// Counter-clockwise convex polygon (strict corners) of 2D points, by Andrew's monotone chain.
/// Returns indices into `points`.
std::vector<int> convexPolygon2d(const std::vector<Eigen::Vector2d>& points) {
  std::vector<int> order(points.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](int a, int b) {
    const auto& pa = points[static_cast<std::size_t>(a)];
    const auto& pb = points[static_cast<std::size_t>(b)];
    return pa.x() < pb.x() || (pa.x() == pb.x() && pa.y() < pb.y());
  });
  double extent2 = 0.0;
  for (const auto& p : points)
    extent2 =
        std::max(extent2, (p - points[static_cast<std::size_t>(order.front())]).squaredNorm());
  const double collinear = kCollinearRelativeTolerance * extent2;
  auto cross = [&](int o, int a, int b) {
    const Eigen::Vector2d oa =
        points[static_cast<std::size_t>(a)] - points[static_cast<std::size_t>(o)];
    const Eigen::Vector2d ob =
        points[static_cast<std::size_t>(b)] - points[static_cast<std::size_t>(o)];
    return oa.x() * ob.y() - oa.y() * ob.x();
  };
  std::vector<int> chain(2 * order.size());
  std::size_t k = 0;
  for (int index : order) {  // lower chain
    while (k >= 2 && cross(chain[k - 2], chain[k - 1], index) <= collinear)
      --k;
    chain[k++] = index;
  }
  const std::size_t lower_size = k + 1;
  for (auto it = order.rbegin() + 1; it != order.rend(); ++it) {  // upper chain
    while (k >= lower_size && cross(chain[k - 2], chain[k - 1], *it) <= collinear)
      --k;
    chain[k++] = *it;
  }
  chain.resize(k > 1 ? k - 1 : k);
  return chain;
}

/// The hull of a set of rank < 3: its extreme points, volume 0; for a planar set, both sides
/// triangulated as fans so that the result is still a closed (flat) surface.
ConvexHull flatHull(const std::vector<Eigen::Vector3d>& points, const Eigen::Vector3d& centroid,
                    const Eigen::Matrix3d& axes, int rank) {
  ConvexHull hull;
  if (rank == 0) {
    hull.vertices.push_back(points.front());
    return hull;
  }
  if (rank == 1) {
    const Eigen::Vector3d axis = axes.col(0);
    auto [lo, hi] = std::minmax_element(points.begin(), points.end(),
                                        [&](const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
                                          return a.dot(axis) < b.dot(axis);
                                        });
    hull.vertices = {*lo, *hi};
    return hull;
  }
  std::vector<Eigen::Vector2d> planar;
  planar.reserve(points.size());
  for (const auto& p : points)
    planar.emplace_back((p - centroid).dot(axes.col(0)), (p - centroid).dot(axes.col(1)));
  const std::vector<int> polygon = convexPolygon2d(planar);
  for (int index : polygon)
    hull.vertices.push_back(points[static_cast<std::size_t>(index)]);
  // The polygon is CCW in the (axis0, axis1) frame: the fan (0, k, k+1) is CCW seen from the side
  // of axis0 x axis1, its reverse from the other side; together a closed flat surface.
  const int n = static_cast<int>(polygon.size());
  for (int k = 1; k + 1 < n; ++k) {
    hull.triangles.push_back({0, k, k + 1});
    hull.triangles.push_back({0, k + 1, k});
  }
  measure(hull);
  hull.volume = 0.0;
  return hull;
}

}  // namespace

ConvexHull computeConvexHull(const std::vector<Eigen::Vector3d>& points) {
  if (points.empty()) throw GeometryError("computeConvexHull: no points (expected at least one)");
  for (std::size_t i = 0; i < points.size(); ++i)
    if (!points[i].allFinite())
      throw GeometryError("computeConvexHull: point " + std::to_string(i) +
                          " has a non-finite coordinate");

  // Rank of the set: singular values of the centred points.
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  for (const auto& p : points)
    centroid += p;
  centroid /= static_cast<double>(points.size());
  Eigen::MatrixXd centred(points.size(), 3);
  for (std::size_t i = 0; i < points.size(); ++i)
    centred.row(static_cast<Eigen::Index>(i)) = (points[i] - centroid).transpose();
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(centred, Eigen::ComputeFullV);  // V is 3 x 3 always
  // With fewer than 3 points the thin SVD has fewer than 3 singular values: pad with zeros.
  Eigen::Vector3d singular = Eigen::Vector3d::Zero();
  singular.head(svd.singularValues().size()) = svd.singularValues();
  double magnitude = 0.0;
  for (const auto& p : points)
    magnitude = std::max(magnitude, p.cwiseAbs().maxCoeff());
  const double rounding =
      kRoundingRelativeTolerance * magnitude * std::sqrt(static_cast<double>(points.size()));
  const double zero = std::max(kFlatRelativeTolerance * singular(0), rounding);
  int rank = 0;
  for (int k = 0; k < 3; ++k)
    if (singular(k) > zero) rank = k + 1;
  if (rank < 3) return flatHull(points, centroid, svd.matrixV(), rank);

  std::vector<coordT> coordinates(3 * points.size());
  for (std::size_t i = 0; i < points.size(); ++i)
    for (int k = 0; k < 3; ++k)
      coordinates[3 * i + static_cast<std::size_t>(k)] = points[i](k);

  CapturedStream errors;
  qhT qh_storage;
  qhT* qh = &qh_storage;
  qh_zero(qh, errors.file());
  char options[] = "qhull Qt";
  const int exit_code = qh_new_qhull(qh, 3, static_cast<int>(points.size()), coordinates.data(),
                                     False, options, nullptr, errors.file());
  ConvexHull hull;
  if (exit_code == 0) {
    // Hull vertices, renumbered in input order.
    std::vector<int> new_index(points.size(), -1);
    for (vertexT* vertex = qh->vertex_list; vertex != nullptr && vertex->next != nullptr;
         vertex = vertex->next)
      new_index[static_cast<std::size_t>(qh_pointid(qh, vertex->point))] = 0;
    for (std::size_t i = 0; i < points.size(); ++i) {
      if (new_index[i] < 0) continue;
      new_index[i] = static_cast<int>(hull.vertices.size());
      hull.vertices.push_back(points[i]);
    }
    for (facetT* facet = qh->facet_list; facet != nullptr && facet->next != nullptr;
         facet = facet->next) {
      if (facet->upperdelaunay) continue;
      const int count = qh_setsize(qh, facet->vertices);
      if (count != 3) continue;  // "Qt" gives triangles; anything else would be a qhull bug
      std::array<int, 3> triangle{};
      for (int k = 0; k < 3; ++k) {
        const auto* vertex = static_cast<const vertexT*>(facet->vertices->e[k].p);
        triangle[static_cast<std::size_t>(k)] =
            new_index[static_cast<std::size_t>(qh_pointid(qh, vertex->point))];
      }
      // Orient counter-clockwise seen from outside: the right-hand normal along qhull's normal.
      const Eigen::Vector3d& a = hull.vertices[static_cast<std::size_t>(triangle[0])];
      const Eigen::Vector3d& b = hull.vertices[static_cast<std::size_t>(triangle[1])];
      const Eigen::Vector3d& c = hull.vertices[static_cast<std::size_t>(triangle[2])];
      const Eigen::Vector3d outward(facet->normal[0], facet->normal[1], facet->normal[2]);
      if ((b - a).cross(c - a).dot(outward) < 0.0) std::swap(triangle[1], triangle[2]);
      hull.triangles.push_back(triangle);
    }
  }
  const std::string message = errors.text();
  qh_freeqhull(qh, !qh_ALL);
  int still_long = 0;
  int total_long = 0;
  qh_memfreeshort(qh, &still_long, &total_long);
  if (exit_code != 0) {
    // qhull's report is a page long (options, statistics); its first QHnnnn line says what failed.
    std::string reason = message;
    if (const auto at = message.find("QH"); at != std::string::npos) {
      const auto end = message.find('\n', at);
      reason = message.substr(at, end == std::string::npos ? std::string::npos : end - at);
    }
    throw GeometryError("computeConvexHull: qhull failed (exit code " + std::to_string(exit_code) +
                        ") on " + std::to_string(points.size()) + " points: " + reason);
  }
  measure(hull);
  return hull;
}

}  // namespace clearance::geometry
