#pragma once
// The generated message types (fastddsgen, from idl/), namespace clearance::msg.

#include "clearance/msg/obstacle.h"
#include "clearance/msg/proximity.h"
#include "clearance/msg/robot.h"
#include "clearance/msg/status.h"
#include "clearance/msg/task.h"
