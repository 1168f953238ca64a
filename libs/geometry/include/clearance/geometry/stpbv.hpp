#pragma once
// STP-BV (Sphere-Torus-Patches Bounding Volume, METHOD.md §1): the ball hull of a body's points
// (radius rho = R - r) grown by r. Its surface is made of small-sphere patches (one per ball-hull
// vertex, radius r), torus patches (one per ball-hull edge, generating radius R) and big-sphere
// patches (one per ball-hull face, radius R). Each patch owns the region of unit directions v for
// which the support point lies on it; regions tile the unit sphere and are bounded by cones
// (small sphere | torus) and planes through the origin (torus | big sphere).
//
// The support is the hot path of every distance query, so the patches are stored in two flat
// arrays (patches, region limits) and the support walks from the previous patch (temporal
// coherence, SupportHint) to the neighbour across the most violated limit.
//
// Frames and units: everything in the body (mesh) frame, metres.

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <vector>

#include "clearance/geometry/convex_shape.hpp"

namespace clearance::geometry {

/// A cone limit of a region: the neighbour's side is {v : axis·v >= cos_angle}.
struct StpBvConeLimit {
  int neighbour = -1;      ///< global patch id (file numbering, see StpBvDescription)
  double cos_angle = 0.0;  ///< cos of the half-angle, l / (2 rho) for an edge of length l
  Eigen::Vector3d axis = Eigen::Vector3d::Zero();  ///< unit; (p - q) / l toward vertex p
};

/// A plane limit (through the origin of the direction space): the big sphere's side is
/// {v : normal·v >= 0}.
struct StpBvPlaneLimit {
  int neighbour = -1;
  Eigen::Vector3d normal = Eigen::Vector3d::Zero();  ///< unit, (pi - C) x (pj - C) normalised
};

/// Small sphere of a ball-hull vertex: centre the vertex, radius r; region = inside all cones.
struct StpBvSmallSphere {
  double radius = 0.0;
  Eigen::Vector3d center = Eigen::Vector3d::Zero();
  std::vector<StpBvConeLimit> cones;
};

/// Big sphere of a ball-hull face triangle: centre C at rho from the three vertices on the inner
/// side, radius R; region = the positive side of the three planes. The vertices are CCW seen from
/// outside; plane k is the one through vertices k and k+1.
struct StpBvBigSphere {
  double radius = 0.0;
  Eigen::Vector3d center = Eigen::Vector3d::Zero();
  std::array<Eigen::Vector3d, 3> vertices{};
  std::array<StpBvPlaneLimit, 3> planes{};
};

/// Torus of a ball-hull edge (p1, p2): circle of centres of centre M = (p1 + p2)/2, axis
/// (p1 - p2)/l and radius sqrt(rho^2 - l^2/4), generating sphere radius R. Its region is outside
/// both cones (toward small spheres 1 and 2) and on the negative side of both planes (toward big
/// spheres 1 and 2). A degenerate torus (between two triangles of one sphere) has an empty region:
/// it is kept only so that files round-trip.
struct StpBvTorus {
  bool real = true;
  double circle_radius = 0.0;
  double sphere_radius = 0.0;
  Eigen::Vector3d center = Eigen::Vector3d::Zero();
  Eigen::Vector3d axis = Eigen::Vector3d::Zero();
  std::array<StpBvConeLimit, 2> cones{};
  std::array<StpBvPlaneLimit, 2> planes{};
};

/// An STP-BV exactly as the reference library's text layout holds it
/// (../shared/data/sch/README.md). Patch ids are global: small spheres [0, Ns), big-sphere
/// triangles [Ns, Ns + Nb), real tori in their order of appearance [Ns + Nb, ...); degenerate tori
/// have no id.
struct StpBvDescription {
  double r = 0.0;  ///< small radius (m)
  double R = 0.0;  ///< big radius (m)
  std::vector<StpBvSmallSphere> small_spheres;
  std::vector<StpBvBigSphere> big_spheres;
  std::vector<StpBvTorus> tori;
};

/// The smallest sphere enclosing `points` (Welzl's algorithm, exact up to rounding); radius 0 for
/// a single point. Throws GeometryError for an empty set.
BoundingSphere smallestEnclosingSphere(const std::vector<Eigen::Vector3d>& points);

class StpBv final : public ConvexShape {
 public:
  /// Largest number of patches the support walk visits before it gives up and scans all patches
  /// (the brute-force fallback). A walk between neighbours of a JVRC-1 body takes 1-3 steps from a
  /// warm hint and rarely more than ~20 from a cold one; 64 leaves room and bounds the cost of a
  /// walk that cycles on a boundary.
  static constexpr int kMaxWalkSteps = 64;
  /// Steps a walk from the hint may take before the walk restarts from the direction grid: a
  /// coherent query stays on the hint's patch or moves to a neighbour; a direction farther away
  /// (EPA, GJK's first iterations, a cold start) is closer to its grid cell's patch than to the
  /// hint's. Measured on two 5000-vertex bodies (tails benchmark): 8 steps gave a deep-query
  /// median of 62 µs, 4 gave 37, 2 gave 28 (1 no better); separated p99 19 -> 9.6 µs.
  static constexpr int kWarmWalkSteps = 2;
  /// Largest side of a face of the direction grid (a cube map of unit directions, each cell
  /// holding the patch whose region holds the cell's centre): 6 x 96 x 96 cells at most.
  static constexpr int kMaxGrid = 96;

  /// A direction counts as inside a region limit when it violates it by at most this much (in
  /// units of cos/dot product). It stops walks from bouncing between two patches across a shared
  /// boundary, where both supports agree; the support is R-Lipschitz, so a direction assigned
  /// to the wrong side by 1e-12 moves the support by about R·1e-12.
  static constexpr double kRegionTolerance = 1e-12;

  /// Builds the runtime patches from a description. Big-sphere triangles linked by plane limits
  /// and sharing their centre (co-spherical faces) are merged into one patch, degenerate tori
  /// dropped. Throws GeometryError
  /// when the description is inconsistent (ids out of range, non-positive radii, r >= R, ...).
  explicit StpBv(StpBvDescription description);

  Eigen::Vector3d coreSupport(const Eigen::Vector3d& direction, SupportHint& hint) const override;
  /// A torus's circle of centres; the spheres' fixed centre (radius 0).
  bool coreCentreCircle(const SupportHint& hint, CentreCircle& circle) const override;
  /// The hint's patch support when `direction` violates none of its region limits by more than
  /// kRegionTolerance.
  bool coreSupportOnHintPatch(const Eigen::Vector3d& direction, const SupportHint& hint,
                              Eigen::Vector3d& support) const override;
  double margin() const override { return description_.r; }
  BoundingSphere boundingSphere() const override { return bounding_sphere_; }

  /// The core support from a scan of all patches, ignoring coherence (the walk's fallback; for
  /// tests and cold queries). `patch` (optional) receives the runtime patch id.
  Eigen::Vector3d coreSupportBruteForce(const Eigen::Vector3d& direction,
                                        int* patch = nullptr) const;

  /// The runtime patch whose region contains `direction`, walking from `hint` (the same walk as
  /// coreSupport). `steps` (optional) receives the number of patches visited, or -1 when the walk
  /// hit kMaxWalkSteps and the brute-force scan answered.
  int locatePatch(const Eigen::Vector3d& direction, int hint, int* steps = nullptr) const;

  double smallRadius() const { return description_.r; }  ///< r (m)
  double bigRadius() const { return description_.R; }    ///< R (m)

  int smallSphereCount() const { return static_cast<int>(description_.small_spheres.size()); }
  /// Big-sphere triangles, as in the file (a merged face counts its triangles).
  int bigSphereCount() const { return static_cast<int>(description_.big_spheres.size()); }
  /// Big-sphere patches after merging co-spherical triangles.
  int mergedBigSphereCount() const { return merged_big_sphere_count_; }
  int realTorusCount() const { return real_torus_count_; }
  int degenerateTorusCount() const {
    return static_cast<int>(description_.tori.size()) - real_torus_count_;
  }
  /// Runtime patches: small spheres, merged big spheres, real tori (the ids a SupportHint holds).
  int patchCount() const { return static_cast<int>(patches_.size()); }

  /// The patch data in the file layout (for IO and inspection).
  const StpBvDescription& description() const { return description_; }

  /// Largest sagitta (m) of the faces: how far the core (ball hull) bulges above the plane of a
  /// big-sphere triangle, rho - sqrt(rho^2 - a^2) with a the triangle's circumradius and
  /// rho = R - r (and, for a torus, above its edge: rho - circle radius). The STP-BV lies within
  /// h_hull + r + this in every direction.
  double largestSagitta() const;

  /// The ball-hull vertices (small-sphere centres), in the body frame.
  std::vector<Eigen::Vector3d> vertices() const;

 private:
  enum class Kind : std::int32_t { kSmallSphere, kBigSphere, kTorus };

  /// One runtime patch. Core support in unit direction v:
  ///   small sphere  center
  ///   big sphere    center + core_radius v
  ///   torus         center + circle_radius w/|w| + core_radius v,  w = -(v - (v·axis) axis)
  struct Patch {
    Eigen::Vector3d center;
    Eigen::Vector3d axis;
    double core_radius;
    double circle_radius;
    std::int32_t first_limit;
    std::int32_t limit_count;
    Kind kind;
  };

  /// A region limit in one uniform form: the patch's side is {v : axis·v >= threshold}; across it
  /// lies patch `next` (runtime id), whose own limits are [next_first, next_first + next_count).
  /// Carrying the neighbour's limit range here lets a walk step read one contiguous block (the
  /// current patch's limits) instead of a patch and then its limits: on 5000-vertex bodies, whose
  /// patch arrays far exceed L2, that is one dependent cache miss per step instead of two.
  struct Limit {
    Eigen::Vector3d axis;
    double threshold;
    std::int32_t next;
    std::int32_t next_first = 0;
    std::int32_t next_count = 0;
  };

  Eigen::Vector3d patchSupport(const Patch& patch, const Eigen::Vector3d& v) const;
  int coldStartPatch(const Eigen::Vector3d& v) const;
  int bruteForcePatch(const Eigen::Vector3d& v) const;
  /// The greedy walk from patch `id`: the patch whose region holds v, or -1 after `max_steps`.
  int walkFrom(const Eigen::Vector3d& v, int id, int max_steps, int* steps) const;
  int gridCell(const Eigen::Vector3d& v) const;
  void buildStartGrid();

  StpBvDescription description_;
  std::vector<Patch> patches_;
  std::vector<Limit> limits_;
  int merged_big_sphere_count_ = 0;
  int real_torus_count_ = 0;
  BoundingSphere bounding_sphere_;
  int grid_ = 0;                           ///< cells per side of a face of the direction grid
  std::vector<std::int32_t> start_cells_;  ///< 6 grid_² patch ids (gridCell order)
};

}  // namespace clearance::geometry
