#pragma once
// The default humanoid with a floating base and without geometry, loaded once, as the control
// tests use it.

#include <cmath>

#include <Eigen/Core>

#include "clearance/model/model.hpp"
#include "clearance/model/urdf_loader.hpp"
#include "robots.hpp"

namespace clearance {

inline const model::Model& humanoid() {
  static const model::Model m = [] {
    model::LoadOptions options;
    options.floating_base = true;
    options.load_geometry = false;
    return model::loadUrdf(testing::defaultHumanoid().urdf, options).model;
  }();
  return m;
}

/// Every joint at the middle of its limits (inside every joint-limit threshold).
inline Eigen::VectorXd midRange(const model::Model& m) {
  Eigen::VectorXd q = m.neutralConfiguration();
  for (const model::Joint& j : m.joints)
    if (j.q_index >= 0 && j.type != model::JointType::Floating && std::isfinite(j.lower) &&
        std::isfinite(j.upper))
      q[j.q_index] = 0.5 * (j.lower + j.upper);
  return q;
}

}  // namespace clearance
