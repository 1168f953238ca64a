#pragma once
// Scenarios: a YAML script of steps, each a condition and the actions it fires, and a statement
// of what success means. Files are written with roles (robot.frames), so one scenario runs on
// every robot; everything a file names is checked against the deployment when it is loaded, and
// an error names the file, the line and the value.
//
//   name: two_contacts
//   duration: 4.0
//   tasks:                      # pushed at t = 0
//     - {name: posture, type: posture, level: 3}
//   steps:
//     - name: reach
//       when: {time: 0.5}       # time | after: S | error_below | distance_below | event: NAME
//       do:
//         - push: {name: reach, type: position, frame: right_gripper, level: 2,
//                  target: {offset: [0.1, 0, 0]}}
//   success:
//     - {error_below: {task: reach, value: 0.01}}
//     - no_collision

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "clearance/config/deployment.hpp"
#include "clearance/control/tasks.hpp"
#include "clearance/sequencer/system.hpp"

namespace clearance::sequencer {

/// Where a task's target comes from, evaluated when the task is pushed or the target moved.
struct TargetSpec {
  enum class Kind { Current, Absolute, Offset, Obstacle, Frame, Reference };
  Kind kind = Kind::Current;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  ///< absolute point, or offset (Frame too)
  std::optional<Eigen::Matrix3d> rotation;             ///< absolute rotation (rpy in the file)
  /// A rotation vector (rad, reference-frame axes) applied to the current target orientation:
  /// R ← exp([turn]×) R (`turn` in the file; exclusive with rpy).
  std::optional<Eigen::Vector3d> turn;
  std::string name;  ///< obstacle name (Obstacle) or frame link (Frame, resolved)
  int link = -1;     ///< Frame
};

/// A pair as a scenario names it: two bodies, or a body and an obstacle (by name).
struct PairRef {
  int body_a = -1;
  int body_b = -1;       ///< -1 for an obstacle
  std::string obstacle;  ///< obstacle name when body_b < 0
  std::string label;     ///< "head / right_gripper", for reports
};

struct TaskSpec {
  std::string name;
  std::string
      type;  ///< frame position orientation com posture gaze joint_limits collision distance
  int level = 0;
  std::optional<double> gain;
  int link = -1, reference_link = -1;
  Eigen::Vector3d offset = Eigen::Vector3d::Zero();
  control::AxisMask axes = control::kAllAxes;
  TargetSpec target;
  Eigen::Vector3d axis = Eigen::Vector3d::UnitX();  ///< gaze
  std::vector<int> joints;                          ///< posture: v indices (empty: all)
  control::CollisionTask::Form form = control::CollisionTask::Form::Multi;
  std::optional<int> rows;    ///< collision N_c (default control.collision_rows)
  std::string pairs = "all";  ///< collision: self | obstacles | all
  std::vector<std::pair<PairRef, double>> weights;  ///< collision, eq. 17 (scalar form)
  std::optional<PairRef> pair;                      ///< distance
  double distance_target = 0.01;                    ///< distance: α0
  std::optional<double> margin;                     ///< joint_limits
  int line = 0;
};

struct WalkSpec {
  int steps = 4;
  double length = 0.15;   ///< m per step
  double duration = 0.8;  ///< s per step
  double height = 0.04;   ///< swing foot lift (m)
  std::string left_foot = "left_foot", right_foot = "right_foot", com = "com";  ///< task names
};

struct FaultSpec {
  enum class Input { Proximity, State } input = Input::Proximity;
  enum class Kind { Stale, NaN } kind = Kind::Stale;
  double duration = 0.2;
};

struct Action {
  enum class Kind {
    Push,
    Remove,
    Update,
    MoveTarget,
    SetLevel,
    AddObstacle,
    MoveObstacle,
    RemoveObstacle,
    Fault,
    Walk
  };
  Kind kind = Kind::Push;
  TaskSpec task;     ///< Push
  std::string name;  ///< Remove, Update, MoveTarget, SetLevel, obstacles
  std::optional<double> gain;
  std::optional<TargetSpec> target;  ///< Update, MoveTarget; MoveObstacle's position
  int level = 0;                     ///< SetLevel
  config::ObstacleConfig obstacle;   ///< AddObstacle
  FaultSpec fault;
  WalkSpec walk;
  int line = 0;
};

struct Condition {
  enum class Kind { Time, After, ErrorBelow, DistanceBelow, Event };
  Kind kind = Kind::Time;
  double value = 0.0;  ///< time (s), delay (s), error or distance threshold
  std::string name;    ///< task (ErrorBelow), event (Event), previous step (After)
  PairRef pair;        ///< DistanceBelow
};

struct Step {
  std::string name;
  Condition when;
  std::vector<Action> actions;
  int line = 0;
};

struct SuccessClause {
  enum class Kind { ErrorBelow, NoCollision, Reached, DistanceAbove };
  Kind kind = Kind::NoCollision;
  std::string name;  ///< task or step
  double value = 0.0;
  PairRef pair;
};

struct Scenario {
  std::string path, name;
  double duration = 5.0;
  std::vector<TaskSpec> tasks;
  std::vector<Step> steps;
  std::vector<SuccessClause> success;
  std::vector<PairRef> watch;  ///< pairs plotted and reported
};

/// Whether a task of `type` reads `field` of its spec (name, type, level and gain: every type).
/// The schema's one table: the parser refuses the fields a type does not read, and encoders
/// write only those it does.
bool taskTypeReads(const std::string& type, const std::string& field);

/// Loads and checks a scenario against a deployment. Throws config::ConfigError
/// "FILE:LINE: KEY: what was expected" for an unknown task type, role, link, pair or field.
Scenario loadScenario(const std::string& path, const System& system);

/// A task command: one `do:` entry of a scenario ({push: {...}}, {remove: NAME}, {update: {...}},
/// {move_target: {...}}, {set_level: {...}}), from any node with that shape (a scenario file, the
/// CLI's JSON, a DDS message turned into a node): one schema and one validation for the three
/// encodings. `origin` names the command in errors. Throws config::ConfigError naming the field.
Action parseCommand(const YAML::Node& node, const System& system, const std::string& origin);

}  // namespace clearance::sequencer
