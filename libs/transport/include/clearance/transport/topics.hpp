#pragma once
// Which topic each message type travels on (DESIGN.md, "DDS interface"): TopicTraits<Msg> maps a
// generated type to its topic, its QoS profiles and its Fast DDS type support, so that
// Writer<msg::RobotState> needs nothing else. One type, one topic.

#include <string>

#include "clearance/msg/obstacle.h"
#include "clearance/msg/proximity.h"
#include "clearance/msg/robot.h"
#include "clearance/msg/status.h"
#include "clearance/msg/task.h"

namespace eprosima::fastdds::dds {
class TopicDataType;
}

namespace clearance::transport {

/// Specialised for every message type of a topic:
///   kName   the topic's short name: topic rt/clearance/<kName>, QoS profiles <kName>_writer and
///           <kName>_reader of the profile file;
///   kKeyed  the type has @key members (instances, dispose);
///   newType a new Fast DDS type support object (the generated <Type>PubSubType).
template <class Msg>
struct TopicTraits;

#define CLEARANCE_TRANSPORT_TOPIC(Type, name, keyed)         \
  template <>                                                \
  struct TopicTraits<msg::Type> {                            \
    static constexpr const char* kName = name;               \
    static constexpr bool kKeyed = keyed;                    \
    static eprosima::fastdds::dds::TopicDataType* newType(); \
  }

CLEARANCE_TRANSPORT_TOPIC(RobotDescription, "robot_description", false);
CLEARANCE_TRANSPORT_TOPIC(RobotState, "robot_state", false);
CLEARANCE_TRANSPORT_TOPIC(ProximityFrame, "proximity", false);
CLEARANCE_TRANSPORT_TOPIC(JointCommand, "joint_command", false);
CLEARANCE_TRANSPORT_TOPIC(Obstacle, "obstacles", true);
CLEARANCE_TRANSPORT_TOPIC(TaskCommand, "task_command", false);
CLEARANCE_TRANSPORT_TOPIC(SequencerCommand, "sequencer_command", false);
CLEARANCE_TRANSPORT_TOPIC(ControllerStatus, "controller_status", false);
CLEARANCE_TRANSPORT_TOPIC(Health, "health", false);

#undef CLEARANCE_TRANSPORT_TOPIC

/// "rt/clearance/<name>": the ROS 2 convention, so that ROS 2 tools list the topics.
inline std::string topicName(const std::string& name) {
  return "rt/clearance/" + name;
}
inline std::string writerProfile(const std::string& name) {
  return name + "_writer";
}
inline std::string readerProfile(const std::string& name) {
  return name + "_reader";
}

/// Reserves the flat bounded sequences of a sample to their IDL bounds, so that taking into it
/// never allocates (see Reader::take).
inline void reserveToBounds(msg::RobotState& s) {
  s.q().reserve(128);
  s.v().reserve(128);
}
inline void reserveToBounds(msg::JointCommand& s) {
  s.v().reserve(128);
}

}  // namespace clearance::transport
