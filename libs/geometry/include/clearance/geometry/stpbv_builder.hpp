#pragma once
// Builds the STP-BV of a point set (METHOD.md §1): the ball hull of radius rho = R - r of the
// points, grown by r. qhull gives the candidate vertices; the ball-hull faces are found by
// gift-wrapping (rolling a rho-ball over the points from face to face around each edge); the
// patches and their region limits follow from the faces.

#include <Eigen/Core>
#include <array>
#include <string>
#include <vector>

#include "clearance/geometry/stpbv.hpp"

namespace clearance::geometry {

struct StpBvOptions {
  double r = 0.005;  ///< small radius (m), > 0
  double R = 1.0;    ///< big radius (m), > r
  /// When the body is too large for R (see buildStpBv), use a larger R instead of failing.
  bool allow_larger_R = true;
};

struct StpBvBuildReport {
  double R_requested = 0.0;
  double R_used = 0.0;
  bool R_enlarged = false;
  int hull_vertices = 0;     ///< convex-hull vertices (the candidates)
  int dropped_vertices = 0;  ///< hull vertices inside the ball hull of the others (no patch)
  int faces = 0;             ///< ball-hull faces, co-spherical triangles merged
  int merged_faces = 0;      ///< faces with 4 or more co-spherical vertices
  int small_spheres = 0;
  int big_spheres = 0;  ///< big-sphere triangles (a merged face counts its triangles)
  int real_tori = 0;
  int degenerate_tori = 0;        ///< diagonals inside merged faces (written with isReal = 0)
  double enclosing_radius = 0.0;  ///< smallest enclosing sphere of the points (m)
  /// m: hull vertices moved by at most this to settle near-ties of co-sphericity (r and R grown
  /// by it); 0 when the points were used as given. See kPerturbationLadder.
  double perturbation = 0.0;
  std::string note;  ///< what was special (degenerate input, R enlarged, ...)
};

/// A point is on a face's sphere (co-spherical: one merged face) when its distance to the centre
/// is at least rho (1 - tolerance). The builder tries these relative tolerances in turn, moving on
/// when the faces found do not close up (points co-spherical to about the tolerance itself can be
/// judged differently from two faces). 1e-10 separates the two cases met in practice: exactly
/// co-spherical points computed in double precision (box sides, cylinder caps: 1e-16) are merged,
/// float-rounded mesh vertices (about 1e-9 off a sphere) stay distinct, thin but exact, faces. A
/// point misjudged by the tolerance moves the surface by about tolerance x rho.
inline constexpr std::array<double, 3> kBallHullToleranceLadder{1e-10, 1e-12, 1e-8};

/// When no tolerance of the ladder closes the faces up (float32-rounded tessellations: rings of
/// points a few 1e-8 m off one sphere, judged on the sphere from one face and off it from the
/// next), the hull vertices are moved by ε = fraction × (their largest coordinate magnitude, at
/// least the enclosing radius), each in a fixed pseudo-random direction, which puts them in
/// general position, and r and R grow by ε (rho unchanged). The volume then still contains every
/// input point and h ≥ h_hull + r holds; its support moves by about 2ε (6e-7 m for a link
/// 0.3 m from its origin at the first fraction). The 3e-6 rung: a float32 2000-segment cylinder
/// of 0.2 m (long sweep seed 100209) needed more than 1e-6, and at 1e-5 its support moved by
/// 1.4e-5 m, beyond the 1e-5 m the sweep allows; at 3e-6 it moves by 4.1e-6 m. The 2e-6 and
/// 5e-6 rungs: the whole 10^4-case sweep left two 2000-segment cases (a cylinder of 0.16 m, seed
/// 104110, and a cone of 0.15 m, seed 109671) that failed below 1e-5 and moved 1.18e-5 and
/// 1.003e-5 m there; with these rungs they move 2.4e-6 and 5.0e-6 m. A denser ladder costs only the
/// cases that fail its lower rungs. Reported in StpBvBuildReport::perturbation and the note.
inline constexpr std::array<double, 5> kPerturbationLadder{1e-6, 2e-6, 3e-6, 5e-6, 1e-5};

/// When neither ladder above closes the faces up, the whole build is retried with R grown by
/// these fractions. A float32 16-segment capsule of 0.6 m (long sweep seed 101918) fails at every
/// R in 0.999-1.01 m under every tolerance and every perturbation up to 1e-3 (so not a near-tie
/// of co-sphericity: three valid faces claim one edge; ball polyhedra need not have a simple
/// graph, two vertices can be joined by two arcs, which the patch layout cannot hold) and builds
/// at 1.02 m. A larger R gives a tighter volume (flatter faces) that still holds every point at
/// depth >= r, never a looser one; that capsule's support moved by 3e-8 m. Reported in R_used
/// and the note.
inline constexpr std::array<double, 3> kBigRadiusNudges{0.0, 0.02, 0.05};

/// The body is too large for R when its smallest enclosing radius reaches this fraction of
/// rho = R - r: near rho the ball hull tends to a sphere of radius rho (faces become hemispheres)
/// and the gift-wrapping becomes ill-conditioned. It was 0.95, then 0.8: the long sweep found
/// float32 torus sections at 0.87-0.9 rho (1.7-1.8 m with R = 1 m) whose STP-BV left points up
/// to 0.49 m outside, then a 16-segment one at 0.79 rho (seed 102833) with points 0.12 m outside;
/// at 0.7 all three build right (a larger R is tighter, not looser: flatter faces).
inline constexpr double kMaxEnclosingRadiusFraction = 0.7;

/// A body too large for R gets R := r + kEnlargedRhoFactor × (smallest enclosing radius).
inline constexpr double kEnlargedRhoFactor = 1.5;

/// The STP-BV description (file layout) of `points` (body frame, m). Validates r > 0, R > r,
/// at least one point, finite coordinates (GeometryError otherwise). Degenerate input is handled
/// explicitly: one point gives a sphere of radius r; two points (or collinear points) a spindle
/// (two small spheres and two half tori); coplanar points a lens-like volume with faces on both
/// sides.
StpBvDescription buildStpBvDescription(const std::vector<Eigen::Vector3d>& points,
                                       const StpBvOptions& options,
                                       StpBvBuildReport* report = nullptr);

/// buildStpBvDescription, then the runtime patches.
StpBv buildStpBv(const std::vector<Eigen::Vector3d>& points, const StpBvOptions& options,
                 StpBvBuildReport* report = nullptr);

/// The R buildStpBv uses for a body of this smallest enclosing radius (options.R, or the
/// enlarged one when the body is too large for it and options.allow_larger_R).
double bigRadiusFor(double enclosing_radius, const StpBvOptions& options);

}  // namespace clearance::geometry
