#pragma once
// The JSON form of the messages, for `clearance echo` (one JSON object per line; its keys are a
// contract) and `clearance pub task --spec` (the task spec's JSON, the scenario's schema).

#include <nlohmann/json.hpp>

#include "clearance/transport/messages.hpp"

namespace clearance::cli {

nlohmann::json toJson(const msg::RobotDescription& m);
nlohmann::json toJson(const msg::RobotState& m);
nlohmann::json toJson(const msg::JointCommand& m);
nlohmann::json toJson(const msg::ProximityFrame& m);
nlohmann::json toJson(const msg::Obstacle& m);
nlohmann::json toJson(const msg::TaskCommand& m);
nlohmann::json toJson(const msg::ControllerStatus& m);
nlohmann::json toJson(const msg::Health& m);
nlohmann::json toJson(const msg::SequencerCommand& m);

/// A task command from the CLI's JSON, the keys of a scenario's `do:` entry: `op` push (the
/// spec is a task entry: name, type, level, gain, frame, reference_frame, offset, axes, target,
/// axis, joints, form, rows, pairs, pair, margin, weights), remove ({name}), update or
/// move_target ({name, gain, target}), set_level ({name, level}). A key the message cannot carry
/// throws std::invalid_argument naming it; everything else is the controller's to check (it
/// parses the command with the scenario's own schema and answers with the reason).
msg::TaskCommand taskCommandFromJson(const std::string& op, const nlohmann::json& spec,
                                     const std::string& request_id);

}  // namespace clearance::cli
