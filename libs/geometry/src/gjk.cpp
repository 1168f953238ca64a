// GJK distance on the cores of two convex shapes, with the signed-volumes sub-algorithm, and the
// core-margin composition of the signed distance. EPA for overlapping cores is in epa.cpp. See
// distance.hpp for the method and the conventions.

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "clearance/geometry/distance.hpp"
#include "minkowski.hpp"

namespace clearance::geometry {
namespace detail {
namespace {

using Eigen::Vector3d;

// A triangle whose sine of angle at its first vertex is below this is treated as a segment, and a
// tetrahedron whose volume is below this fraction of the product of its edge lengths as flat:
// their signed areas/volumes are rounding noise and their signs carry no information.
constexpr double kFlatTriangleSineSquared = 1e-20;
constexpr double kFlatTetrahedronRatio = 1e-12;

// Strictly the same sign; a zero is never "the same" so that the boundary cases go to the
// lower-dimensional sub-simplex, whose answer is then exact.
inline bool sameSign(double a, double b) {
  return (a > 0.0 && b > 0.0) || (a < 0.0 && b < 0.0);
}

/// A sub-simplex of the current simplex (indices into it), with the barycentric coordinates of
/// its point closest to the origin and that point's squared norm.
struct SubSimplex {
  int count = 0;
  std::array<int, 4> index{};
  std::array<double, 4> lambda{};
  double distance_squared = 0.0;
};

SubSimplex vertexOnly(const Vector3d* w, int i) {
  SubSimplex s;
  s.count = 1;
  s.index[0] = i;
  s.lambda[0] = 1.0;
  s.distance_squared = w[i].squaredNorm();
  return s;
}

SubSimplex closestOnSegment(const Vector3d* w, int i, int j) {
  const Vector3d edge = w[j] - w[i];
  const double edge_squared = edge.squaredNorm();
  if (!(edge_squared > 0.0)) return vertexOnly(w, i);
  const double t = -w[i].dot(edge) / edge_squared;
  if (t <= 0.0) return vertexOnly(w, i);
  if (t >= 1.0) return vertexOnly(w, j);
  SubSimplex s;
  s.count = 2;
  s.index[0] = i;
  s.index[1] = j;
  s.lambda[0] = 1.0 - t;
  s.lambda[1] = t;
  s.distance_squared = (s.lambda[0] * w[i] + s.lambda[1] * w[j]).squaredNorm();
  return s;
}

inline void keepCloser(SubSimplex& best, const SubSimplex& candidate) {
  if (best.count == 0 || candidate.distance_squared < best.distance_squared) best = candidate;
}

SubSimplex closestOnTriangle(const Vector3d* w, int i, int j, int k) {
  const Vector3d e1 = w[j] - w[i];
  const Vector3d e2 = w[k] - w[i];
  const Vector3d n = e1.cross(e2);
  const double n_squared = n.squaredNorm();
  SubSimplex best;
  if (!(n_squared > kFlatTriangleSineSquared * e1.squaredNorm() * e2.squaredNorm())) {
    keepCloser(best, closestOnSegment(w, i, j));
    keepCloser(best, closestOnSegment(w, j, k));
    keepCloser(best, closestOnSegment(w, i, k));
    return best;
  }
  // Project the origin on the plane, then compare signed areas on the coordinate plane where the
  // triangle's projection is largest (signed volumes, Montanari et al. 2017).
  const Vector3d origin_projection = (w[i].dot(n) / n_squared) * n;
  int axis = 0;
  n.cwiseAbs().maxCoeff(&axis);
  const int x = (axis + 1) % 3;
  const int y = (axis + 2) % 3;
  auto area = [x, y](const Vector3d& p, const Vector3d& q, const Vector3d& r) {
    return (q[x] - p[x]) * (r[y] - p[y]) - (q[y] - p[y]) * (r[x] - p[x]);
  };
  const double total = n[axis];  // = area(w[i], w[j], w[k]) by construction
  const double area_i = area(origin_projection, w[j], w[k]);
  const double area_j = area(w[i], origin_projection, w[k]);
  const double area_k = area(w[i], w[j], origin_projection);
  const bool inside_i = sameSign(total, area_i);
  const bool inside_j = sameSign(total, area_j);
  const bool inside_k = sameSign(total, area_k);
  if (inside_i && inside_j && inside_k) {
    best.count = 3;
    best.index = {i, j, k, 0};
    best.lambda = {area_i / total, area_j / total, area_k / total, 0.0};
    best.distance_squared =
        (best.lambda[0] * w[i] + best.lambda[1] * w[j] + best.lambda[2] * w[k]).squaredNorm();
    return best;
  }
  // Beyond an edge: the answer is on one of the edges facing the origin.
  if (!inside_i) keepCloser(best, closestOnSegment(w, j, k));
  if (!inside_j) keepCloser(best, closestOnSegment(w, i, k));
  if (!inside_k) keepCloser(best, closestOnSegment(w, i, j));
  return best;
}

inline double signedVolume(const Vector3d& p, const Vector3d& q, const Vector3d& r,
                           const Vector3d& s) {
  return (q - p).dot((r - p).cross(s - p));
}

SubSimplex closestOnTetrahedron(const Vector3d* w) {
  const Vector3d zero = Vector3d::Zero();
  const double total = signedVolume(w[0], w[1], w[2], w[3]);
  // Volumes with the origin in place of each vertex: the unnormalised barycentric coordinates.
  const std::array<double, 4> partial = {
      signedVolume(zero, w[1], w[2], w[3]), signedVolume(w[0], zero, w[2], w[3]),
      signedVolume(w[0], w[1], zero, w[3]), signedVolume(w[0], w[1], w[2], zero)};
  const double scale = (w[1] - w[0]).norm() * (w[2] - w[0]).norm() * (w[3] - w[0]).norm();
  const bool flat = !(std::abs(total) > kFlatTetrahedronRatio * scale);
  SubSimplex best;
  if (!flat && sameSign(total, partial[0]) && sameSign(total, partial[1]) &&
      sameSign(total, partial[2]) && sameSign(total, partial[3])) {
    best.count = 4;
    best.index = {0, 1, 2, 3};
    for (int f = 0; f < 4; ++f)
      best.lambda[f] = partial[f] / total;
    best.distance_squared = 0.0;
    return best;
  }
  static constexpr int kFacet[4][3] = {{1, 2, 3}, {0, 2, 3}, {0, 1, 3}, {0, 1, 2}};
  for (int f = 0; f < 4; ++f)
    if (flat || !sameSign(total, partial[f]))
      keepCloser(best, closestOnTriangle(w, kFacet[f][0], kFacet[f][1], kFacet[f][2]));
  return best;
}

/// The point of the convex hull of the simplex's first `size` vertices closest to the origin:
/// returns it and writes the smallest sub-simplex holding it to `sub`. The simplex is untouched,
/// so that a step which makes no progress can keep the previous one.
Vector3d closestSubSimplex(const Simplex& simplex, int size, SubSimplex& sub) {
  std::array<Vector3d, 4> w;
  for (int i = 0; i < size; ++i)
    w[i] = simplex.vertex[i].w;
  switch (size) {
    case 1:
      sub = vertexOnly(w.data(), 0);
      break;
    case 2:
      sub = closestOnSegment(w.data(), 0, 1);
      break;
    case 3:
      sub = closestOnTriangle(w.data(), 0, 1, 2);
      break;
    default:
      sub = closestOnTetrahedron(w.data());
      break;
  }
  Vector3d closest = Vector3d::Zero();
  for (int i = 0; i < sub.count; ++i)
    closest += sub.lambda[i] * w[sub.index[i]];
  return closest;
}

/// Shrinks the simplex to `sub` in place. Valid because every sub-simplex lists its indices in
/// increasing order, so vertex index[i] >= i is read before slot index[i] can be overwritten.
void keepSubSimplex(const SubSimplex& sub, Simplex& simplex) {
  for (int i = 0; i < sub.count; ++i) {
    if (sub.index[i] != i) simplex.vertex[i] = simplex.vertex[sub.index[i]];
    simplex.lambda[i] = sub.lambda[i];
  }
  simplex.size = sub.count;
}

}  // namespace

namespace {

/// Newton steps of facingCentres between two tori, and the angle step (rad) at which they stop.
/// From the alternated start the steps converge quadratically: 2-3 reach 1e-12 rad.
constexpr int kCentreNewtonSteps = 5;
constexpr double kCentreSettled = 1e-12;

/// The unit normal (from b toward a, a's frame) along the line of the two patches' facing
/// centres of curvature: each centre is the one facing the other (facingCentre). With at most
/// one torus, one alternation is exact. For two tori it is the pair of circle points each
/// farthest from the other, a critical point of f(θ, φ) = |c_a(θ) - c_b(φ)|^2 over the circles'
/// angles: alternating converges only linearly there (each map's gain is about
/// rho_circle / |c - M| ≈ 1 on STP-BVs), so Newton's method on (θ, φ) finishes it. `near_a` is
/// a point near a's patch, to start from. NaN when the centres coincide.
Vector3d facingCentres(const CentreCircle& circle_a, const CentreCircle& circle_b,
                       const Vector3d& near_a) {
  Vector3d cb = facingCentre(circle_b, near_a);
  Vector3d ca = facingCentre(circle_a, cb);
  cb = facingCentre(circle_b, ca);
  const double ra = circle_a.radius, rb = circle_b.radius;
  if (ra > 0.0 && rb > 0.0) {
    // c_a = M_a + ra u_a, c_b = M_b + rb u_b with u unit and normal to its axis; t = axis x u.
    Vector3d ua = (ca - circle_a.centre) / ra, ub = (cb - circle_b.centre) / rb;
    for (int k = 0; k < kCentreNewtonSteps; ++k) {
      const Vector3d ta = circle_a.axis.cross(ua), tb = circle_b.axis.cross(ub);
      const Vector3d d = (circle_a.centre + ra * ua) - (circle_b.centre + rb * ub);
      // Half the gradient and Hessian of f.
      const double g0 = ra * d.dot(ta), g1 = -rb * d.dot(tb);
      const double h00 = ra * (ra - d.dot(ua)), h11 = rb * (rb + d.dot(ub));
      const double h01 = -ra * rb * ta.dot(tb);
      const double det = h00 * h11 - h01 * h01;
      // A maximum has a negative definite Hessian; elsewhere keep the alternated centres.
      if (!(h00 < 0.0 && det > 0.0)) break;
      const double step_a = -(h11 * g0 - h01 * g1) / det;
      const double step_b = -(h00 * g1 - h01 * g0) / det;
      if (!(std::abs(step_a) < 0.5 && std::abs(step_b) < 0.5)) break;
      ua = (ua + step_a * ta).normalized();
      ub = (ub + step_b * tb).normalized();
      if (std::abs(step_a) + std::abs(step_b) <= kCentreSettled) break;
    }
    ca = circle_a.centre + ra * ua;
    cb = circle_b.centre + rb * ub;
  }
  const Vector3d centres = ca - cb;
  const double centres_norm = centres.norm();
  if (!(centres_norm > 0.0)) return Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
  return centres / centres_norm;
}

}  // namespace

bool CoreDifference::patchPairCertificate(const SupportVertex& last,
                                          const DistanceSettings& settings,
                                          SupportVertex& out) const {
  CentreCircle circle_a, circle_b;
  if (!a_.coreCentreCircle(hint_a_, circle_a) || !b_.coreCentreCircle(hint_b_, circle_b))
    return false;
  circle_b.centre = rotation_ab_ * circle_b.centre + translation_ab_;  // to a's frame
  circle_b.axis = rotation_ab_ * circle_b.axis;
  const Vector3d n = facingCentres(circle_a, circle_b, last.a);
  if (!n.allFinite()) return false;
  if (!a_.coreSupportOnHintPatch(-n, hint_a_, out.a)) return false;
  if (!b_.coreSupportOnHintPatch(rotation_ab_.transpose() * n, hint_b_, out.b_local)) return false;
  out.b = rotation_ab_ * out.b_local + translation_ab_;
  out.w = out.a - out.b;
  const double lower = n.dot(out.w);
  if (!(lower > settings.touching_tolerance)) return false;
  const double upper = out.w.norm();
  return upper - lower <=
         std::max(settings.absolute_tolerance, settings.relative_tolerance * upper);
}

// Plain GJK search directions (along -v) on purpose. Measured on the JVRC-1 STP-BV pair of the
// proximity benchmark (R_WRIST_Y_S / WAIST_R_S, r = 5 mm, R = 1 m), default tolerances, mean GJK
// iterations per query: warm 200 Hz trajectory plain 3.76, Nesterov momentum (Montaut et al.,
// RSS 2022, with the plain-step certificate and fall-back safeguards) 4.13 unnormalised and 7.15
// normalised, a sphere-fit curvature extrapolation 3.98; cold random poses plain 7.82, Nesterov
// 7.28, extrapolation 7.18. The warm start already leaves only the linear tail on curved patches,
// where the extra steps cost more than they save.
GjkOutcome runGjk(CoreDifference& difference, const DistanceCache& cache,
                  const Vector3d& initial_normal, double margin_sum,
                  const DistanceSettings& settings) {
  // The simplex lives in the outcome: it is reduced in place and never copied.
  GjkOutcome outcome;
  Simplex& simplex = outcome.simplex;
  simplex.size = 0;
  Vector3d& v = outcome.closest;
  int iterations = 0;
  const double touching_squared = settings.touching_tolerance * settings.touching_tolerance;

  if (cache.valid && cache.simplex_size > 0 && cache.simplex_size <= 4) {
    // Last query's simplex at the new poses: still points of A - B, usually still the closest
    // features. It costs no support query.
    const int size = cache.simplex_size;
    for (int i = 0; i < size; ++i)
      difference.place(cache.simplex_a[i], cache.simplex_b[i], simplex.vertex[i]);
    SubSimplex sub;
    v = closestSubSimplex(simplex, size, sub);
    keepSubSimplex(sub, simplex);
    if (!v.allFinite()) {
      simplex.size = 0;
    } else if (simplex.size == 4) {
      outcome.kind = GjkOutcome::Kind::Overlap;
      return outcome;
    }
  }
  if (simplex.size == 0) {
    // The closest point v of A - B points from b toward a: the first search goes along -normal.
    simplex.size = 1;
    simplex.lambda[0] = 1.0;
    difference.support(-initial_normal, simplex.vertex[0]);
    v = simplex.vertex[0].w;
    iterations = 1;
  }

  // Every exit breaks out of the loop, so that the one `return outcome` below is elided (NRVO)
  // rather than copying the simplex.
  GjkOutcome::Kind kind = GjkOutcome::Kind::Separated;
  while (true) {
    const double v_squared = v.squaredNorm();
    if (v_squared <= touching_squared) {
      kind = GjkOutcome::Kind::Overlap;
      break;
    }
    if (iterations >= settings.max_iterations) {
      kind = GjkOutcome::Kind::IterationCap;
      break;
    }
    const double v_norm = std::sqrt(v_squared);
    const Vector3d search = v / v_norm;
    SupportVertex& w = simplex.vertex[simplex.size];  // the free slot; kept only if it helps
    difference.support(-search, w);
    ++iterations;
    // search·w is a lower bound of the core distance (every point x of A - B has
    // search·x >= search·w).
    const double lower_bound = search.dot(w.w);
    if (lower_bound > settings.early_exit_distance + margin_sum) {
      outcome.lower_bound = lower_bound;
      kind = GjkOutcome::Kind::EarlyExit;
      break;
    }
    // Duality gap |v| - v·w/|v|, multiplied by |v| to save a division.
    const double v_dot_w = v.dot(w.w);
    const double gap_times_norm = v_squared - v_dot_w;
    const bool converged = gap_times_norm <= std::max(settings.absolute_tolerance * v_norm,
                                                      settings.relative_tolerance * v_squared);
    // A support point already in the simplex cannot improve it (exact for polytopes, whose
    // supports are vertices): v is as close as it gets.
    bool repeated = false;
    for (int i = 0; i < simplex.size; ++i)
      repeated = repeated || (simplex.vertex[i].w == w.w);
    if (converged || repeated) {
      kind = GjkOutcome::Kind::Separated;
      break;
    }
    // The support's patches may already be the closest pair: on fine hulls (patches a few
    // millimetres wide) GJK reaches them long before its linear tail on the curved patches meets
    // the tolerance, and the certificate then ends the query exactly (see minkowski.hpp).
    SupportVertex exact;
    if (difference.patchPairCertificate(w, settings, exact)) {
      simplex.vertex[0] = exact;
      simplex.lambda[0] = 1.0;
      simplex.size = 1;
      v = exact.w;
      kind = GjkOutcome::Kind::Separated;
      break;
    }

    SubSimplex sub;
    const Vector3d v_next = closestSubSimplex(simplex, simplex.size + 1, sub);
    if (sub.count == 4) {
      keepSubSimplex(sub, simplex);
      v = v_next;
      kind = GjkOutcome::Kind::Overlap;  // the origin is inside the tetrahedron
      break;
    }
    if (!(v_next.squaredNorm() < v_squared)) {
      // No progress: rounding has taken over. A non-positive lower bound means the origin is
      // (numerically) in A - B.
      kind = v_dot_w <= 0.0 ? GjkOutcome::Kind::Overlap : GjkOutcome::Kind::Separated;
      break;
    }
    keepSubSimplex(sub, simplex);
    v = v_next;
  }
  outcome.kind = kind;
  outcome.iterations = iterations;
  return outcome;
}

void witnessPoints(const Simplex& simplex, Vector3d& point_a, Vector3d& point_b) {
  point_a.setZero();
  point_b.setZero();
  for (int i = 0; i < simplex.size; ++i) {
    point_a += simplex.lambda[i] * simplex.vertex[i].a;
    point_b += simplex.lambda[i] * simplex.vertex[i].b;
  }
}

namespace {

/// What the curvature steps need of a query, in a's frame.
struct CurvatureFrame {
  const ConvexShape& a;
  const ConvexShape& b;
  const Eigen::Isometry3d& pose_a;
  const Eigen::Matrix3d& rotation_a;
  const Eigen::Matrix3d& rotation_ab;
  const Eigen::Vector3d& translation_ab;
  double margin_a;
  double margin_b;
};

/// Smallest turn of the normal (rad) from which the curvature steps estimate the bodies'
/// effective radii by a secant: below it the supports' motion is rounding.
constexpr double kSecantMinStep = 1e-9;

enum class CurvatureOutcome {
  kCertified,   ///< `result` and `cache` hold the answer (GJK's duality-gap rule, or early exit)
  kMissed,      ///< no step was certified: GJK takes over
  kCoresTouch,  ///< the cores touch or overlap along a step's normal: GJK and EPA's case
};

/// Up to `steps` curvature steps (DistanceSettings::curvature_steps) from the normal `n` (a's
/// frame, from b toward a). `tried` counts the support queries spent, whatever the outcome.
CurvatureOutcome curvatureSteps(const CurvatureFrame& f, Eigen::Vector3d n, int steps,
                                const DistanceSettings& settings, DistanceCache& cache,
                                DistanceResult& result, int& tried) {
  using Eigen::Vector3d;
  const ConvexShape& a = f.a;
  const ConvexShape& b = f.b;
  const double margin_a = f.margin_a, margin_b = f.margin_b;
  // Only cores made of sphere patches (STP-BVs, spheres) have centres of curvature.
  CentreCircle circle_a, circle_b;
  if (!a.coreCentreCircle(cache.hint_a, circle_a) || !b.coreCentreCircle(cache.hint_b, circle_b))
    return CurvatureOutcome::kMissed;
  // The last step's normal and supports (from step 1 on), for the secant.
  Vector3d previous_n = Vector3d::Zero(), previous_pa = Vector3d::Zero(),
           previous_pb = Vector3d::Zero();
  // The supports along n, when the last step already has them (see below).
  bool supports_known = false;
  Vector3d known_a = Vector3d::Zero(), known_b_local = Vector3d::Zero();
  for (int step = 0; step < steps; ++step) {
    ++tried;
    const Vector3d pa = supports_known ? known_a : a.coreSupport(-n, cache.hint_a);
    const Vector3d pb_local =
        supports_known ? known_b_local : b.coreSupport(f.rotation_ab.transpose() * n, cache.hint_b);
    const Vector3d pb = f.rotation_ab * pb_local + f.translation_ab;
    const Vector3d separation = pa - pb;
    // n·(x - y) over x in A, y in B is smallest at (pa, pb): a lower bound of the core distance;
    // |pa - pb| is an upper bound.
    const double lower = n.dot(separation);
    if (!(lower > settings.touching_tolerance)) return CurvatureOutcome::kCoresTouch;
    const double upper = separation.norm();
    if (lower > settings.early_exit_distance + margin_a + margin_b) {
      result.distance = lower - margin_a - margin_b;
      result.normal = f.rotation_a * n;
      result.point_a = f.pose_a * (pa - margin_a * n);
      result.point_b = f.pose_a * (pb + margin_b * n);
      result.iterations = tried;
      result.status = DistanceStatus::EarlyExit;
      return CurvatureOutcome::kCertified;  // the cache keeps its last certified state
    }
    if (upper - lower <=
        std::max(settings.absolute_tolerance, settings.relative_tolerance * upper)) {
      const Vector3d normal = separation / upper;
      result.distance = upper - margin_a - margin_b;
      result.point_a = f.pose_a * (pa - margin_a * normal);
      result.point_b = f.pose_a * (pb + margin_b * normal);
      result.normal = f.rotation_a * normal;
      result.iterations = tried;
      result.status =
          upper > margin_a + margin_b ? DistanceStatus::Separated : DistanceStatus::Overlapping;
      cache.last_direction = normal;
      cache.simplex_size = 1;
      cache.simplex_a[0] = pa;
      cache.simplex_b[0] = pb_local;
      return CurvatureOutcome::kCertified;
    }
    if (step + 1 == steps) break;  // no step left to take the next normal
    // Centres facing each other, on the patches the supports just found: a torus's depends on
    // where the other centre is.
    a.coreCentreCircle(cache.hint_a, circle_a);
    b.coreCentreCircle(cache.hint_b, circle_b);
    circle_b.centre = f.rotation_ab * circle_b.centre + f.translation_ab;
    circle_b.axis = f.rotation_ab * circle_b.axis;
    const Vector3d n_patch = facingCentres(circle_a, circle_b, pa);
    if (!n_patch.allFinite()) return CurvatureOutcome::kMissed;
    Vector3d next = n_patch;
    // When both patches' regions hold n_patch, their supports along it are the next step's:
    // kept, so that step walks nowhere.
    supports_known =
        a.coreSupportOnHintPatch(-n_patch, cache.hint_a, known_a) &&
        b.coreSupportOnHintPatch(f.rotation_ab.transpose() * n_patch, cache.hint_b, known_b_local);
    if (settings.curvature_secant && step > 0 && !supports_known) {
      // The patches just found are not the closest pair: step toward centres placed by the
      // curvature the last step measured (DistanceSettings::curvature_secant).
      const Vector3d dn = n - previous_n;
      const double dn2 = dn.squaredNorm();
      if (dn2 > kSecantMinStep * kSecantMinStep) {
        const double rho_a = std::max(0.0, -(pa - previous_pa).dot(dn) / dn2);
        const double rho_b = std::max(0.0, (pb - previous_pb).dot(dn) / dn2);
        const Vector3d centres = separation + (rho_a + rho_b) * n;  // c_a - c_b
        const double length = centres.norm();
        if (length > 0.0 && std::isfinite(length)) next = centres / length;
      }
    }
    previous_n = n;
    previous_pa = pa;
    previous_pb = pb;
    n = next;
  }
  return CurvatureOutcome::kMissed;
}

}  // namespace
}  // namespace detail

const char* toString(DistanceStatus status) {
  switch (status) {
    case DistanceStatus::Separated:
      return "separated";
    case DistanceStatus::Overlapping:
      return "overlapping";
    case DistanceStatus::DeepPenetration:
      return "deep_penetration";
    case DistanceStatus::IterationCap:
      return "iteration_cap";
    case DistanceStatus::EpaCapReached:
      return "epa_cap_reached";
    case DistanceStatus::Degenerate:
      return "degenerate";
    case DistanceStatus::EarlyExit:
      return "early_exit";
    case DistanceStatus::InvalidInput:
      return "invalid_input";
  }
  return "unknown";
}

DistanceResult computeDistance(const ConvexShape& a, const Eigen::Isometry3d& pose_a,
                               const ConvexShape& b, const Eigen::Isometry3d& pose_b,
                               DistanceCache& cache, const DistanceSettings& settings) noexcept {
  using Eigen::Matrix3d;
  using Eigen::Vector3d;
  DistanceResult result;
  // Only the affine 3x4 parts are used. x - x is 0 for finite x and NaN for NaN and ±inf, so one
  // vectorised sum over both poses tells whether every entry is finite.
  const double finite_probe =
      (pose_a.affine() - pose_a.affine()).sum() + (pose_b.affine() - pose_b.affine()).sum();
  if (!(finite_probe == 0.0)) {
    result.status = DistanceStatus::InvalidInput;
    cache.valid = false;
    return result;
  }

  // Work in the frame of a: only b's directions and support points are transformed.
  const Matrix3d rotation_a = pose_a.linear();
  const Matrix3d rotation_ab = rotation_a.transpose() * pose_b.linear();
  const Vector3d translation_ab =
      rotation_a.transpose() * (pose_b.translation() - pose_a.translation());
  detail::CoreDifference difference(a, b, rotation_ab, translation_ab, cache.hint_a, cache.hint_b);
  const double margin_a = a.margin();
  const double margin_b = b.margin();

  Vector3d initial_normal = Vector3d::UnitX();
  if (cache.valid && cache.last_direction.allFinite()) {
    initial_normal = cache.last_direction;
  } else {
    // Cold start: from b's origin toward a's.
    const double centre_distance = translation_ab.norm();
    if (centre_distance > 0.0) initial_normal = -translation_ab / centre_distance;
  }

  int curvature_steps_tried = 0;  // counted in the result's iterations when GJK takes over
  const detail::CurvatureFrame frame{
      a, b, pose_a, rotation_a, rotation_ab, translation_ab, margin_a, margin_b};
  const bool try_curvature =
      cache.valid && settings.curvature_steps > 0 && cache.curvature_skip == 0;
  if (cache.valid && cache.curvature_skip > 0) --cache.curvature_skip;
  if (try_curvature) {
    const detail::CurvatureOutcome outcome =
        detail::curvatureSteps(frame, initial_normal, settings.curvature_steps, settings, cache,
                               result, curvature_steps_tried);
    if (outcome == detail::CurvatureOutcome::kCertified) {
      cache.curvature_backoff = 0;
      return result;
    }
    // Missed (patches a few millimetres wide on a fine hull): back off, since each miss costs
    // as much as the GJK iterations it fails to save. Touching cores are EPA's regime, not a
    // miss: the steps stop there at their first support, and the pair returns to them as soon
    // as the cores part.
    if (outcome == detail::CurvatureOutcome::kMissed) {
      cache.curvature_backoff = std::min(2 * cache.curvature_backoff + 1, kCurvatureMaxSkip);
      cache.curvature_skip = cache.curvature_backoff;
    }
  }
  const detail::GjkOutcome gjk =
      detail::runGjk(difference, cache, initial_normal, margin_a + margin_b, settings);

  double core_distance = 0.0;
  Vector3d normal = initial_normal;  // frame a, from b toward a
  Vector3d core_point_a, core_point_b;
  int iterations = gjk.iterations + curvature_steps_tried;
  DistanceStatus status = DistanceStatus::Separated;
  const detail::Simplex* final_simplex = &gjk.simplex;
  detail::EpaOutcome epa;

  if (gjk.kind == detail::GjkOutcome::Kind::Overlap) {
    // The last normal points from b toward a, so the outward normal of A - B at the last
    // witness is its opposite: EPA seeds its polytope around it (epa.cpp). Cold: no guess.
    const Vector3d warm_outward = cache.valid ? Vector3d(-initial_normal) : Vector3d::Zero();
    epa = detail::runEpa(difference, gjk.simplex, settings, warm_outward);
    final_simplex = &epa.support;
    core_distance = -epa.depth;
    normal = epa.normal;
    core_point_a = epa.point_a;
    core_point_b = epa.point_b;
    iterations += epa.iterations;
    status = epa.status;
  } else {
    detail::witnessPoints(gjk.simplex, core_point_a, core_point_b);
    const double v_norm = gjk.closest.norm();  // > touching_tolerance >= 0 here
    if (v_norm > 0.0) normal = gjk.closest / v_norm;
    core_distance = v_norm;
    switch (gjk.kind) {
      case detail::GjkOutcome::Kind::IterationCap:
        status = DistanceStatus::IterationCap;
        break;
      case detail::GjkOutcome::Kind::EarlyExit:
        status = DistanceStatus::EarlyExit;
        core_distance = gjk.lower_bound;
        break;
      default:
        status = core_distance > margin_a + margin_b ? DistanceStatus::Separated
                                                     : DistanceStatus::Overlapping;
        break;
    }
  }

  // Grow the cores by their margins along the normal.
  result.distance = core_distance - margin_a - margin_b;
  result.point_a = pose_a * (core_point_a - margin_a * normal);
  result.point_b = pose_a * (core_point_b + margin_b * normal);
  result.normal = rotation_a * normal;
  result.iterations = iterations;
  result.status = status;

  cache.last_direction = normal;
  cache.simplex_size = final_simplex->size;
  for (int i = 0; i < final_simplex->size; ++i) {
    cache.simplex_a[i] = final_simplex->vertex[i].a;
    cache.simplex_b[i] = final_simplex->vertex[i].b_local;
  }
  cache.valid = true;
  return result;
}

}  // namespace clearance::geometry
