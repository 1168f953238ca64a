#pragma once
// What the controller reads of a proximity frame: one small value per checked pair. The control
// library never sees the proximity engine (DESIGN.md): `clearance sim` and the transport fill these
// from ProximityData / the proximity topic, pointing at the gradients where they already are.

#include <Eigen/Core>
#include <cstdint>

namespace clearance::control {

/// Identifies a checked pair across frames: its slot in the proximity frame's layout (self pairs
/// first, then body-obstacle slots). Stable for the life of a proximity model.
using PairKey = std::uint32_t;

struct DistanceSample {
  PairKey pair = 0;
  double distance = 0.0;    ///< signed δ (m); a lower bound when !exact
  double activation = 0.0;  ///< α of eq. 14 (m)
  bool exact = false;       ///< false: culled by the broad phase (far), gradient meaningless
  const double* gradient = nullptr;  ///< ∂δ/∂q over v (nv values), owned by the frame

  Eigen::Map<const Eigen::VectorXd> gradientVector(int nv) const {
    return Eigen::Map<const Eigen::VectorXd>(gradient, nv);
  }
};

struct ProximityInput {
  std::uint64_t state_seq = 0;  ///< the robot state the distances were computed at
  std::int64_t stamp_ns = 0;    ///< monotonic stamp of that computation
  const DistanceSample* samples = nullptr;
  int count = 0;
  bool valid = false;  ///< false until a first frame arrives
};

}  // namespace clearance::control
