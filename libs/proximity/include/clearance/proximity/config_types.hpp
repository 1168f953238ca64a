#pragma once
// The sections of the deployment file that configure proximity. They are defined and read by
// libs/config; proximity's API takes them by these names.

#include "clearance/config/deployment.hpp"

namespace clearance::proximity {

using config::DeploymentConfig;
using config::ObstacleConfig;
using config::PairPattern;
using config::PairsConfig;
using config::ProximityConfig;
using config::Radii;
using config::resolveConfigPath;
using config::RobotConfig;
using config::sharedDataDirectory;

}  // namespace clearance::proximity
