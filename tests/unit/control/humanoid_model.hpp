#pragma once
// The default humanoid with a floating base and without geometry, loaded once, as the control
// tests use it.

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

}  // namespace clearance
