// EPA (expanding polytope algorithm) for the penetration depth of overlapping cores: grow a
// polytope inside A - B from GJK's final simplex toward the boundary point nearest the origin.
// Fixed capacity (kEpaMaxVertices), no allocation; every failure returns the best estimate.
//
// Depth and normal. For cores overlapping by depth d, the nearest boundary point of A - B is
// d·m with m the outward normal there; translating a by d along -m separates them. So the normal
// reported (the direction in which moving a increases the distance) is -m, and the witnesses
// satisfy point_a - point_b = d·m = -d·normal: the separated convention
// point_a - point_b = distance·normal with distance = -d.

#include <algorithm>
#include <array>
#include <cmath>

#include "minkowski.hpp"

namespace clearance::geometry::detail {
namespace {

using Eigen::Vector3d;

constexpr int kMaxVertices = kEpaMaxVertices;
constexpr int kMaxFaces = 2 * kEpaMaxVertices + 8;
// A face whose doubled area is below this fraction of the product of two of its edge lengths is
// a sliver with no reliable normal.
constexpr double kSliverSine = 1e-10;
// Warm seeding (runEpa's warm_outward, DistanceSettings::epa_seed_directions): the ring's tilt
// (rad) from the last outward normal. A warm query's nearest boundary point has moved a little,
// so the polytope starts with small faces around it and the main loop refines there, with
// supports a patch or two apart (cheap walks), instead of first splitting GJK's tetrahedron with
// directions that jump across both bodies. Tilts of 0.02 and 0.1 rad did no better.
constexpr double kSeedTilt = 0.05;
// At most this many ring directions are used, whatever the setting asks, so that the main loop
// keeps room in the polytope.
constexpr int kMaxSeedDirections = 16;

struct Face {
  std::array<int, 3> vertex;         ///< counter-clockwise seen from outside
  std::array<int, 3> adjacent;       ///< face across edge e = (vertex[e], vertex[e+1])
  std::array<int, 3> adjacent_edge;  ///< that edge's index in the adjacent face
  Vector3d normal;                   ///< unit, outward
  double distance;                   ///< normal · vertex: signed distance of the plane to 0
  bool alive;
};

struct HorizonEdge {
  int face;  ///< the face that stays
  int edge;  ///< its edge on the horizon
};

class Polytope {
 public:
  std::array<SupportVertex, kMaxVertices> vertices;
  int vertex_count = 0;
  std::array<Face, kMaxFaces> faces;
  int face_count = 0;  ///< slots in use (alive or free)
  std::array<int, kMaxFaces> free_faces;
  int free_count = 0;
  std::array<HorizonEdge, kMaxFaces> horizon;
  int horizon_count = 0;
  bool overflow = false;
  /// A face counts as visible from a new vertex lying on its plane up to this (m): a support point
  /// on an edge of the polytope (supports may return any point of a flat support feature) would
  /// otherwise leave a zero-area face between the vertex and that edge.
  double coplanar_tolerance = 0.0;

  /// Empties the polytope (the arrays keep their stale contents, unread).
  void reset() {
    vertex_count = 0;
    face_count = 0;
    free_count = 0;
    horizon_count = 0;
    overflow = false;
    coplanar_tolerance = 0.0;
  }

  /// Creates face (i, j, k) in a free slot; -1 when out of slots or a sliver.
  int addFace(int i, int j, int k) {
    const Vector3d& p = vertices[i].w;
    const Vector3d e1 = vertices[j].w - p;
    const Vector3d e2 = vertices[k].w - p;
    const Vector3d n = e1.cross(e2);
    const double n_norm = n.norm();
    if (!(n_norm > kSliverSine * std::sqrt(e1.squaredNorm() * e2.squaredNorm()))) return -1;
    int slot;
    if (free_count > 0) {
      slot = free_faces[--free_count];
    } else if (face_count < kMaxFaces) {
      slot = face_count++;
    } else {
      return -1;
    }
    Face& f = faces[slot];
    f.vertex = {i, j, k};
    f.adjacent = {-1, -1, -1};
    f.adjacent_edge = {-1, -1, -1};
    f.normal = n / n_norm;
    f.distance = f.normal.dot(p);
    f.alive = true;
    return slot;
  }

  void removeFace(int slot) {
    faces[slot].alive = false;
    free_faces[free_count++] = slot;
  }

  static void link(Face& f, int edge_f, int index_f, Face& g, int edge_g, int index_g) {
    f.adjacent[edge_f] = index_g;
    f.adjacent_edge[edge_f] = edge_g;
    g.adjacent[edge_g] = index_f;
    g.adjacent_edge[edge_g] = edge_f;
  }

  /// Depth-first walk over the faces visible from `point`, removing them and recording the
  /// horizon in order. Entered through `edge` of face `slot`.
  void silhouette(int slot, int edge, const Vector3d& point) {
    Face& f = faces[slot];
    if (!f.alive) return;
    if (f.normal.dot(point) - f.distance > -coplanar_tolerance) {
      removeFace(slot);
      const int next = (edge + 1) % 3;
      const int after = (edge + 2) % 3;
      silhouette(f.adjacent[next], f.adjacent_edge[next], point);
      silhouette(f.adjacent[after], f.adjacent_edge[after], point);
    } else if (horizon_count < kMaxFaces) {
      horizon[horizon_count++] = {slot, edge};
    } else {
      overflow = true;
    }
  }

  int nearestFace() const {
    int best = -1;
    double best_distance = 0.0;
    for (int i = 0; i < face_count; ++i)
      if (faces[i].alive && (best < 0 || faces[i].distance < best_distance)) {
        best = i;
        best_distance = faces[i].distance;
      }
    return best;
  }

  /// Adds `new_vertex` (already stored) seen from face `seed`: replaces the visible faces by a fan
  /// from the vertex to the horizon. False if the topology could not be kept valid.
  bool expand(int seed, int new_vertex) {
    const Vector3d point = vertices[new_vertex].w;
    horizon_count = 0;
    overflow = false;
    const Face seed_face = faces[seed];
    removeFace(seed);
    for (int e = 0; e < 3; ++e)
      silhouette(seed_face.adjacent[e], seed_face.adjacent_edge[e], point);
    if (overflow || horizon_count < 3) return false;

    // Fan: the face on horizon edge (p, q) of a kept face is (q, p, new_vertex); its edge 0 is
    // shared with the kept face, edges 1 (p, new) and 2 (new, q) with the neighbouring fans.
    std::array<int, kMaxFaces> fan;
    for (int h = 0; h < horizon_count; ++h) {
      Face& kept = faces[horizon[h].face];
      const int e = horizon[h].edge;
      const int p = kept.vertex[e];
      const int q = kept.vertex[(e + 1) % 3];
      const int slot = addFace(q, p, new_vertex);
      if (slot < 0) return false;
      fan[h] = slot;
      link(faces[slot], 0, slot, faces[horizon[h].face], e, horizon[h].face);
    }
    for (int h = 0; h < horizon_count; ++h) {
      Face& f = faces[fan[h]];
      const int p = f.vertex[1];
      int match = -1;
      for (int g = 0; g < horizon_count; ++g)
        if (faces[fan[g]].vertex[0] == p) {
          if (match >= 0) return false;  // horizon is not a simple loop
          match = g;
        }
      if (match < 0) return false;
      link(f, 1, fan[h], faces[fan[match]], 2, fan[match]);
    }
    return true;
  }
};

/// Barycentric coordinates of the projection of the origin on the plane of `face`.
std::array<double, 3> originBarycentric(const Polytope& polytope, const Face& face) {
  const Vector3d projection = face.distance * face.normal;
  const Vector3d& w0 = polytope.vertices[face.vertex[0]].w;
  const Vector3d& w1 = polytope.vertices[face.vertex[1]].w;
  const Vector3d& w2 = polytope.vertices[face.vertex[2]].w;
  std::array<double, 3> lambda = {face.normal.dot((w1 - projection).cross(w2 - projection)),
                                  face.normal.dot((w2 - projection).cross(w0 - projection)),
                                  face.normal.dot((w0 - projection).cross(w1 - projection))};
  const double sum = lambda[0] + lambda[1] + lambda[2];  // twice the area, > 0
  for (double& l : lambda)
    l /= sum;
  return lambda;
}

/// Result from the nearest face `nearest`. A Minkowski difference of polytopes has flat faces
/// (parallelograms of edge pairs, translated faces) that EPA splits into coplanar triangles of
/// equal distance; the origin projects into only one of them, and only that one gives witness
/// points with point_a - point_b = depth * m. So among the faces within `slack` of the nearest
/// one, take the one the origin projects into; if none (rounding), clamp the nearest's.
EpaOutcome outcomeFromFace(const Polytope& polytope, const Face& nearest, double slack,
                           DistanceStatus status, int iterations) {
  constexpr double kInside = -1e-12;  // barycentric rounding allowance
  const Face* chosen = &nearest;
  std::array<double, 3> lambda = originBarycentric(polytope, nearest);
  if (std::min({lambda[0], lambda[1], lambda[2]}) < kInside) {
    for (int i = 0; i < polytope.face_count; ++i) {
      const Face& face = polytope.faces[i];
      if (!face.alive || face.distance > nearest.distance + slack) continue;
      const std::array<double, 3> candidate = originBarycentric(polytope, face);
      if (std::min({candidate[0], candidate[1], candidate[2]}) >= kInside) {
        chosen = &face;
        lambda = candidate;
        break;
      }
    }
  }
  double sum = 0.0;
  for (double& l : lambda) {
    l = std::max(l, 0.0);
    sum += l;
  }
  EpaOutcome out;
  out.status = status;
  out.iterations = iterations;
  out.depth = std::max(chosen->distance, 0.0);
  out.normal = -chosen->normal;
  const SupportVertex& v0 = polytope.vertices[chosen->vertex[0]];
  const SupportVertex& v1 = polytope.vertices[chosen->vertex[1]];
  const SupportVertex& v2 = polytope.vertices[chosen->vertex[2]];
  out.point_a = (lambda[0] * v0.a + lambda[1] * v1.a + lambda[2] * v2.a) / sum;
  out.point_b = (lambda[0] * v0.b + lambda[1] * v1.b + lambda[2] * v2.b) / sum;
  out.support.size = 3;
  out.support.vertex = {v0, v1, v2, v2};
  out.support.lambda = {lambda[0] / sum, lambda[1] / sum, lambda[2] / sum, 0.0};
  return out;
}

/// Cores touching in a direction A - B has no extent in (beyond the origin): depth 0, normal
/// -direction, witnesses from GJK's closest point.
EpaOutcome touching(const Simplex& gjk_simplex, const Vector3d& outward, int iterations,
                    DistanceStatus status) {
  EpaOutcome out;
  out.status = status;
  out.iterations = iterations;
  out.depth = 0.0;
  out.normal = -outward;
  witnessPoints(gjk_simplex, out.point_a, out.point_b);
  out.support = gjk_simplex;
  return out;
}

/// Any unit vector orthogonal to the unit vector `u`.
Vector3d orthogonal(const Vector3d& u) {
  int axis = 0;
  u.cwiseAbs().minCoeff(&axis);
  return u.cross(Vector3d::Unit(axis)).normalized();
}

/// Adds the supports at `outward` (unit) and at `ring` directions kSeedTilt around it to a valid
/// polytope, each one that lies beyond a face (it is a point of A - B, so the polytope stays
/// inside it). False if an expansion could not keep the topology valid.
bool seedAround(CoreDifference& difference, const Vector3d& outward, int ring, double tolerance,
                Polytope& polytope, int& iterations) {
  const Vector3d u1 = orthogonal(outward);
  const Vector3d u2 = outward.cross(u1);
  for (int k = -1; k < ring && polytope.vertex_count < kMaxVertices; ++k) {
    Vector3d direction = outward;
    if (k >= 0) {
      const double angle = k * (2.0 * M_PI / ring);
      direction =
          (outward + kSeedTilt * (std::cos(angle) * u1 + std::sin(angle) * u2)).normalized();
    }
    SupportVertex w;
    difference.support(direction, w);
    ++iterations;
    int farthest = -1;
    double beyond_most = polytope.coplanar_tolerance + tolerance;
    for (int i = 0; i < polytope.face_count; ++i) {
      const Face& face = polytope.faces[i];
      if (!face.alive) continue;
      const double beyond = face.normal.dot(w.w) - face.distance;
      if (beyond > beyond_most) {
        beyond_most = beyond;
        farthest = i;
      }
    }
    if (farthest < 0) continue;  // inside the polytope already
    const int vertex = polytope.vertex_count++;
    polytope.vertices[vertex] = w;
    if (!polytope.expand(farthest, vertex)) return false;
  }
  return true;
}

/// One EPA run in `polytope` (empty on entry). Sets `seeding_failed` and returns early when the
/// warm seeding broke the topology, for runEpa to start again unseeded.
EpaOutcome runEpaIn(Polytope& polytope, CoreDifference& difference, const Simplex& gjk_simplex,
                    const DistanceSettings& settings, const Vector3d& warm_outward,
                    bool& seeding_failed) {
  const double tolerance = settings.epa_absolute_tolerance;
  int iterations = 0;
  for (int i = 0; i < gjk_simplex.size; ++i)
    polytope.vertices[i] = gjk_simplex.vertex[i];
  polytope.vertex_count = gjk_simplex.size;
  auto& vertex = polytope.vertices;

  // A flat tetrahedron from GJK carries no volume: keep its largest face and grow from there.
  if (polytope.vertex_count == 4) {
    const double volume = (vertex[1].w - vertex[0].w)
                              .dot((vertex[2].w - vertex[0].w).cross(vertex[3].w - vertex[0].w));
    const double scale = (vertex[1].w - vertex[0].w).norm() * (vertex[2].w - vertex[0].w).norm() *
                         (vertex[3].w - vertex[0].w).norm();
    if (!(std::abs(volume) > 1e-12 * scale)) {
      int drop = 0;
      double largest = -1.0;
      static constexpr int kFacet[4][3] = {{1, 2, 3}, {0, 2, 3}, {0, 1, 3}, {0, 1, 2}};
      for (int f = 0; f < 4; ++f) {
        const double area = (vertex[kFacet[f][1]].w - vertex[kFacet[f][0]].w)
                                .cross(vertex[kFacet[f][2]].w - vertex[kFacet[f][0]].w)
                                .squaredNorm();
        if (area > largest) {
          largest = area;
          drop = f;
        }
      }
      for (int i = drop; i < 3; ++i)
        vertex[i] = vertex[i + 1];
      polytope.vertex_count = 3;
    }
  }

  // Grow a point or a segment toward a tetrahedron. A direction in which A - B has no extent
  // beyond the origin is one the cores can be separated along at zero depth: that is the answer.
  if (polytope.vertex_count == 1) {
    static const std::array<Vector3d, 6> kAxes = {Vector3d::UnitX(), -Vector3d::UnitX(),
                                                  Vector3d::UnitY(), -Vector3d::UnitY(),
                                                  Vector3d::UnitZ(), -Vector3d::UnitZ()};
    for (const Vector3d& axis : kAxes) {
      SupportVertex w;
      difference.support(axis, w);
      ++iterations;
      if (axis.dot(w.w) <= tolerance)
        return touching(gjk_simplex, axis, iterations, DistanceStatus::DeepPenetration);
      if ((w.w - vertex[0].w).squaredNorm() > 0.0) {
        vertex[1] = w;
        polytope.vertex_count = 2;
        break;
      }
    }
    if (polytope.vertex_count == 1)
      return touching(gjk_simplex, Vector3d::UnitX(), iterations, DistanceStatus::Degenerate);
  }
  if (polytope.vertex_count == 2) {
    const Vector3d axis = (vertex[1].w - vertex[0].w).normalized();
    const Vector3d u1 = orthogonal(axis);
    const Vector3d u2 = axis.cross(u1);
    for (int k = 0; k < 6 && polytope.vertex_count == 2; ++k) {
      const double angle = k * (M_PI / 3.0);
      const Vector3d direction = std::cos(angle) * u1 + std::sin(angle) * u2;
      SupportVertex w;
      difference.support(direction, w);
      ++iterations;
      if (direction.dot(w.w - vertex[0].w) <= tolerance)
        return touching(gjk_simplex, direction, iterations, DistanceStatus::DeepPenetration);
      vertex[2] = w;
      polytope.vertex_count = 3;
    }
  }
  if (polytope.vertex_count == 3) {
    const Vector3d n = (vertex[1].w - vertex[0].w).cross(vertex[2].w - vertex[0].w);
    const double n_norm = n.norm();
    if (!(n_norm > 0.0))
      return touching(gjk_simplex, orthogonal((vertex[1].w - vertex[0].w).normalized()), iterations,
                      DistanceStatus::Degenerate);
    const Vector3d direction = n / n_norm;
    SupportVertex w;
    difference.support(direction, w);
    ++iterations;
    if (direction.dot(w.w - vertex[0].w) <= tolerance) {
      return touching(gjk_simplex, direction, iterations, DistanceStatus::DeepPenetration);
    }
    vertex[3] = w;
    polytope.vertex_count = 4;
  }

  // Rounding of a plane test is ~1e-16 of the coordinates; 1e-11 of the size is far above it and
  // far below any depth of interest.
  double size = 0.0;
  for (int i = 0; i < 4; ++i)
    size = std::max(size, vertex[i].w.norm());
  polytope.coplanar_tolerance = 1e-11 * size;

  // The tetrahedron's four faces, each oriented away from its opposite vertex.
  static constexpr int kFacet[4][3] = {{1, 2, 3}, {0, 2, 3}, {0, 1, 3}, {0, 1, 2}};
  std::array<int, 4> tetra_faces;
  for (int f = 0; f < 4; ++f) {
    int i = kFacet[f][0], j = kFacet[f][1], k = kFacet[f][2];
    const Vector3d n = (vertex[j].w - vertex[i].w).cross(vertex[k].w - vertex[i].w);
    if (n.dot(vertex[f].w - vertex[i].w) > 0.0) std::swap(j, k);
    tetra_faces[f] = polytope.addFace(i, j, k);
    if (tetra_faces[f] < 0)
      return touching(gjk_simplex, Vector3d::UnitX(), iterations, DistanceStatus::Degenerate);
  }
  for (int f = 0; f < 4; ++f)
    for (int e = 0; e < 3; ++e) {
      Face& face = polytope.faces[tetra_faces[f]];
      if (face.adjacent[e] >= 0) continue;
      const int p = face.vertex[e], q = face.vertex[(e + 1) % 3];
      for (int g = 0; g < 4; ++g) {
        if (g == f) continue;
        Face& other = polytope.faces[tetra_faces[g]];
        for (int h = 0; h < 3; ++h)
          if (other.vertex[h] == q && other.vertex[(h + 1) % 3] == p)
            Polytope::link(face, e, tetra_faces[f], other, h, tetra_faces[g]);
      }
    }

  if (settings.epa_seed_directions > 0 && warm_outward.squaredNorm() > 0.0 &&
      !seedAround(difference, warm_outward,
                  std::min(settings.epa_seed_directions, kMaxSeedDirections), tolerance, polytope,
                  iterations)) {
    seeding_failed = true;
    return EpaOutcome{};
  }

  // Convergence tolerance of a face: the gap between its plane and the support beyond it.
  auto slack = [&](const Face& face) {
    return std::max(tolerance, settings.epa_relative_tolerance * std::abs(face.distance));
  };
  const int max_iterations =
      std::min(settings.epa_max_iterations + iterations, kMaxVertices - 4 + iterations);
  while (true) {
    const int nearest = polytope.nearestFace();
    if (nearest < 0)
      return touching(gjk_simplex, Vector3d::UnitX(), iterations, DistanceStatus::Degenerate);
    const Face& face = polytope.faces[nearest];
    if (iterations >= max_iterations || polytope.vertex_count >= kMaxVertices)
      return outcomeFromFace(polytope, face, slack(face), DistanceStatus::EpaCapReached,
                             iterations);
    SupportVertex w;
    difference.support(face.normal, w);
    ++iterations;
    const double gap = face.normal.dot(w.w) - face.distance;
    if (gap <= slack(face))
      return outcomeFromFace(polytope, face, slack(face), DistanceStatus::DeepPenetration,
                             iterations);
    const Face best = face;  // the polytope may be left broken below
    const int new_vertex = polytope.vertex_count++;
    polytope.vertices[new_vertex] = w;
    if (!polytope.expand(nearest, new_vertex))
      return outcomeFromFace(polytope, best, slack(best), DistanceStatus::Degenerate, iterations);
  }
}

}  // namespace

EpaOutcome runEpa(CoreDifference& difference, const Simplex& gjk_simplex,
                  const DistanceSettings& settings, const Vector3d& warm_outward) {
  // One polytope for both attempts: it is about 35 KB, and a control thread's stack should not
  // hold two.
  Polytope polytope;
  bool seeding_failed = false;
  EpaOutcome out =
      runEpaIn(polytope, difference, gjk_simplex, settings, warm_outward, seeding_failed);
  if (!seeding_failed) return out;
  // The topology broke while seeding (rare): start again from GJK's simplex, unseeded.
  polytope.reset();
  return runEpaIn(polytope, difference, gjk_simplex, settings, Vector3d::Zero(), seeding_failed);
}

}  // namespace clearance::geometry::detail
