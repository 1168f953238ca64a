#pragma once
// Signed distance between two convex shapes given by core support functions and margins
// (convex_shape.hpp), with witness points and a normal. The narrow phase of the proximity engine.
//
// Method.
//  * GJK on the cores, in the frame of shape a (so only b's support directions and points are
//    transformed). The sub-algorithm that finds the point of the current simplex closest to the
//    origin is the signed-volumes method (Montanari, Petrinic, Barbieri, ACM TOG 2017): barycentric
//    coordinates from signed volumes/areas, triangles projected on the coordinate plane where
//    their area is largest, so that nearly flat simplices keep meaningful signs.
//  * signed distance = core distance - margin_a - margin_b. When the cores are separated this is
//    exact for any overlap of the grown shapes up to the margins (shallow penetration), and the
//    witness points and the normal move continuously through contact (METHOD.md §1).
//  * When the cores themselves overlap (or touch within `touching_tolerance`), the core
//    penetration depth comes from EPA (expanding polytope) on the Minkowski difference of the
//    cores, seeded with GJK's final simplex. Its normal is the outward normal of the face of the
//    polytope nearest the origin; at contact that face is the one GJK's closest point lies on,
//    so the normal is continuous through contact. A Minkowski difference without volume (crossing
//    segments, coincident points: capsule/capsule, sphere/sphere cores) has zero core depth in a
//    direction it has no extent in, and that direction is the normal.
//  * Warm start (DistanceCache): the previous normal is the first search direction and the support
//    hints resume the previous support features, so a query on a smooth trajectory usually
//    converges in 1-3 iterations.
//  * Curvature steps (DistanceSettings::curvature_steps): on a warm query of two sphere-patch
//    cores (STP-BVs, spheres), Newton-like steps along the line of the centres of curvature
//    usually certify the answer in one or two support queries, before GJK is needed at all.
//  * Patch-pair certificate: at every GJK iteration on such cores, the two patches the support
//    just found are tested as the closest pair (their facing centres give the normal; it must lie
//    in both patches' regions and meet GJK's duality-gap rule). On fine hulls, whose patches are
//    a few millimetres wide, GJK reaches the right pair long before its linear tail on the curved
//    patches meets the tolerance: on two 5000-vertex bodies (clearance_tails_bench) separated
//    queries took 9.7 support queries on average without it and 5.2 with it.
//
// Conventions. Everything the caller sees is in the world frame, metres. `normal` is a unit
// vector such that translating shape a along +normal increases the signed distance (it points
// from b toward a); point_a - point_b = distance * normal in every case, separated or not.
//
// Guarantees. computeDistance never throws, never allocates (the simplex and the EPA polytope
// live in fixed-size arrays on the stack, caps below), always returns within the iteration caps,
// and never returns NaN for finite poses. distance(a, b) equals distance(b, a) to the tolerances,
// with opposite normals and swapped points.

#include <Eigen/Geometry>
#include <array>
#include <limits>

#include "clearance/geometry/convex_shape.hpp"

namespace clearance::geometry {

/// Tolerances and caps. Defaults suit a 200 Hz proximity cycle; gradient checks against finite
/// differences want tighter tolerances (for example relative 1e-12, absolute 1e-13).
struct DistanceSettings {
  /// GJK stops when the duality gap of the core distance, |v| - v·w/|v| (upper bound minus lower
  /// bound, v the current closest point and w the new support point), is at most
  /// max(absolute_tolerance, relative_tolerance * |v|).
  double relative_tolerance = 1e-6;
  double absolute_tolerance = 1e-9;  ///< m
  /// GJK iteration cap (one iteration = one support query of each shape). Reaching it returns the
  /// current estimate, an upper bound of the distance, with status IterationCap.
  int max_iterations = 64;
  /// Core distance (m) at or below which the cores are taken to touch: the depth and normal then
  /// come from EPA, since v/|v| carries no direction any more.
  double touching_tolerance = 1e-10;
  /// EPA stops when the support in the nearest face's normal lies within
  /// max(epa_absolute_tolerance, epa_relative_tolerance * depth) of that face's plane.
  double epa_relative_tolerance = 1e-6;
  double epa_absolute_tolerance = 1e-9;  ///< m
  /// EPA iteration cap (one iteration = one new polytope vertex); at most kEpaMaxVertices - 4.
  int epa_max_iterations = 100;
  /// On a warm query, supports EPA adds around the last normal before its main loop: the one at
  /// that normal and this many on a ring 0.05 rad around it (0 disables the seeding; at most 16
  /// are used). Why: from GJK's tetrahedron alone a warm query split it with directions that
  /// jump across both bodies, and did worse than a cold one. Measured on two 5000-vertex bodies
  /// at core depths of 0-2 cm (clearance_tails_bench): 46.5 support queries a deep query
  /// unseeded, 30.6 cold, 26.7 seeded with 4 (6 or 8: no better); the deep median 28 -> 13 us,
  /// p99 64 -> 41 us. Deeper (3-14 cm, tests) it costs its 5 supports and saves about as many.
  int epa_seed_directions = 4;
  /// Curvature steps tried before GJK on a warm query of two shapes whose cores are made of
  /// sphere patches (ConvexShape::coreCentreCircle): from the last normal n, the supports
  /// p_a = s_A(-n), p_b = s_B(n) and the centres of curvature c_a, c_b of their patches, facing
  /// each other (ConvexShape::coreCentreCircle, facingCentre: a torus's centre depends on the other
  /// point; two tori's are solved by Newton's method, gjk.cpp).
  /// The closest points of two sphere patches lie on their line of centres, so
  /// n' = (c_a - c_b)/|c_a - c_b| is exact in one step once the patches are the right ones. A
  /// step is accepted only when its duality gap |p_a - p_b| - n·(p_a - p_b) meets GJK's stopping
  /// rule above, so the answer is certified exactly as GJK's is; otherwise GJK runs as usual from
  /// the same cache. Why: GJK alone converges only linearly on the large, nearly flat big-sphere
  /// patches (3.4-4.4 support queries per warm query on JVRC-1 pairs with R = 1 m). Measured on
  /// three JVRC-1 pairs along 200 Hz paths: mean query time 0.38-0.54 us -> 0.18-0.24 us with 4
  /// steps (2 give 0.23-0.33, 8 no better than 4). Cold queries do not try them: from the
  /// centre-to-centre direction they cost more than they save (1.13 -> 1.31 us). 0 disables them.
  /// A pair whose steps miss backs off (DistanceCache::curvature_skip): on bodies of 2000-5000
  /// hull vertices, whose patches are a few millimetres wide, they often miss, and trying them
  /// at every query cost more than GJK alone (separated median 3.4 -> 2.2 us at 2000
  /// vertices, 4.3 -> 2.5 at 5000 with the back-off; clearance_tails_bench).
  int curvature_steps = 4;
  /// From the second curvature step on, when the patches just found are not the closest pair,
  /// step toward centres placed by the curvature the last step measured instead of the patches'
  /// own: each support moved by about -rho_a dn (a) and rho_b dn (b) when the normal turned by
  /// dn, so c_a - c_b = p_a - p_b + (rho_a + rho_b) n. Why: on a fine hull a patch's centre lies
  /// R behind the surface while the body bends with its own radius (a few centimetres), so the
  /// plain step to the next patch pair covers only about (rho_a + rho_b) / 2R of the way and the
  /// steps miss. Measured on two bodies of 5000 hull vertices (clearance_tails_bench, same
  /// runs): separated supports per query 5.2 -> 4.7, separated p99 7.8-8.0 -> 5.6-6.1 us, at 2000
  /// vertices 5.2-5.7 -> 4.2-4.4 us; at 500, whose patches are coarser, the plain steps certify
  /// more often (separated median 0.44 -> 0.54 us, p99 unchanged). The answer is certified by
  /// the same duality gap either way, so this changes the work, never the result.
  bool curvature_secant = true;
  /// Once a lower bound of the signed distance exceeds this (m), stop early: `distance` is then
  /// that lower bound (status EarlyExit). For broad phases that only need "far beyond α".
  double early_exit_distance = std::numeric_limits<double>::infinity();
};

/// The longest run of queries for which a pair whose curvature steps keep missing skips them
/// (DistanceCache::curvature_skip): such a pair still tries them once in 16 queries.
inline constexpr int kCurvatureMaxSkip = 15;

/// Capacity of the EPA polytope (vertices). Faces of a closed triangulated polytope number at most
/// twice the vertices.
inline constexpr int kEpaMaxVertices = 128;

/// Warm-start state of one pair, carried from one query to the next by the caller. Tied to the
/// order (a, b) of the pair: use one cache per ordered pair.
struct DistanceCache {
  /// Unit normal of the last result in the frame of shape a (from b toward a).
  Eigen::Vector3d last_direction = Eigen::Vector3d::UnitX();
  SupportHint hint_a;
  SupportHint hint_b;
  /// The last query's final simplex as pairs of core points, a's in a's frame and b's in b's
  /// frame. They are points of the cores whatever the new poses, so the next query starts from
  /// the simplex placed at the new poses: when the closest features have not changed, one support
  /// query confirms it.
  std::array<Eigen::Vector3d, 4> simplex_a;
  std::array<Eigen::Vector3d, 4> simplex_b;
  int simplex_size = 0;
  /// False until a query has filled the cache; a cold query starts from the centre direction.
  bool valid = false;
  /// Back-off of the curvature steps (DistanceSettings::curvature_steps) for this pair: after a
  /// query whose steps did not certify the answer, the next `curvature_skip` queries go straight
  /// to GJK; the skip doubles at each further miss (1, 3, 7, 15, at most kCurvatureMaxSkip) and
  /// falls back to 0 at a success. A step that finds the cores touching (EPA's regime) leaves it
  /// as it was: the steps stop there at their first support.
  int curvature_skip = 0;
  int curvature_backoff = 0;

  void reset() {
    last_direction = Eigen::Vector3d::UnitX();
    hint_a = SupportHint{};
    hint_b = SupportHint{};
    simplex_size = 0;
    valid = false;
    curvature_skip = 0;
    curvature_backoff = 0;
  }
};

enum class DistanceStatus {
  Separated,        ///< converged; the shapes are apart (distance > 0)
  Overlapping,      ///< converged; the shapes overlap within their margins, cores apart (exact)
  DeepPenetration,  ///< converged; the cores overlap, depth from EPA (distance < 0)
  IterationCap,     ///< GJK hit max_iterations: distance is an upper bound (best estimate)
  EpaCapReached,    ///< EPA hit its iteration or vertex cap: |distance| is a lower bound of depth
  Degenerate,       ///< EPA could not grow a valid polytope (numerically flat): best estimate
  EarlyExit,        ///< distance is a lower bound above settings.early_exit_distance
  InvalidInput,     ///< a pose is not finite: distance 0 and unit-x normal, meaningless
};

const char* toString(DistanceStatus status);

struct DistanceResult {
  double distance = 0.0;  ///< signed, m: > 0 apart, < 0 penetration depth
  Eigen::Vector3d point_a = Eigen::Vector3d::Zero();  ///< world, on a's surface
  Eigen::Vector3d point_b = Eigen::Vector3d::Zero();  ///< world, on b's surface
  Eigen::Vector3d normal = Eigen::Vector3d::UnitX();  ///< world, unit, from b toward a
  int iterations = 0;  ///< support queries of each shape: curvature steps, GJK and EPA
  DistanceStatus status = DistanceStatus::Separated;
};

/// Signed distance of shape a at pose_a and shape b at pose_b (shape frames to world). Updates
/// `cache` for the next query of the same pair. See the top of this file.
DistanceResult computeDistance(const ConvexShape& a, const Eigen::Isometry3d& pose_a,
                               const ConvexShape& b, const Eigen::Isometry3d& pose_b,
                               DistanceCache& cache,
                               const DistanceSettings& settings = {}) noexcept;

}  // namespace clearance::geometry
