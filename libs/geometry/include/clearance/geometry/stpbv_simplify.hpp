#pragma once
// Bounded simplification of an STP-BV: fewer vertices, a support that stays within a stated
// error of the unsimplified body's, and that never falls below it (the simplified body contains
// the original).
//
// Why it holds. An STP-BV is K ⊕ B_r with K the ball hull of radius ρ = R − r of its points.
// Take a subset Q of the points P and e1 > 0, and let K' be the ball hull of Q of radius
// ρ − e1. If every point of P lies within e1 of K' (P ⊂ K' ⊕ B_e1, itself ball-convex of radius
// ρ), then the ball hull of P of radius ρ is inside it too, so the original STP-BV is inside
// K' ⊕ B_(r+e1) = STP-BV(Q, r + e1, R): h_orig ≤ h_simp. And K' is inside the ball hull of P of
// radius ρ − e1, which exceeds that of radius ρ by at most the change of the sagitta of a chord
// as long as the body's diameter D: h_simp ≤ h_orig + e1 + s(ρ − e1, D) − s(ρ, D). e1 is the
// largest value that keeps that sum within max_error.
//
// How Q is found. Farthest-point sampling seeds it; then, until every point of P is inside
// STP-BV(Q, e1, ρ) (= K' ⊕ B_e1, checked by signed distance), the quarter of the outside
// points farthest out join Q. max_error wins over max_vertices: Q grows past max_vertices when
// the error needs it, and the report says so.

#include <Eigen/Core>
#include <vector>

#include "clearance/geometry/stpbv.hpp"
#include "clearance/geometry/stpbv_builder.hpp"

namespace clearance::geometry {

struct StpBvSimplifyOptions {
  double max_error = 0.002;  ///< m: h_simp ≤ h_orig + max_error in every direction
  int max_vertices = 0;      ///< a target (0: none); max_error wins when both cannot hold
};

struct StpBvSimplifyReport {
  int hull_vertices = 0;  ///< of the unsimplified body
  int vertices = 0;       ///< kept
  bool max_vertices_met = true;
  double grown_radius = 0.0;  ///< e1, the small radius's growth (m)
  double bound = 0.0;         ///< the proven support bound, ≤ max_error (m)
  int rounds = 0;             ///< containment checks
};

/// The simplified STP-BV of `points` (the same r and R as `options`; R as buildStpBv would use
/// it, enlarged for a large body when allowed). Throws GeometryError when max_error is not
/// positive or leaves no room (r + e1 ≥ R).
StpBv simplifyStpBv(const std::vector<Eigen::Vector3d>& points, const StpBvOptions& options,
                    const StpBvSimplifyOptions& simplify, StpBvSimplifyReport* report = nullptr);

}  // namespace clearance::geometry
