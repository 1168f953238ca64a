// The generated type support of every topic; kept out of topics.hpp so that code using the
// transport does not see Fast DDS's TopicDataType.

#include "clearance/transport/topics.hpp"

#include "clearance/msg/obstaclePubSubTypes.h"
#include "clearance/msg/proximityPubSubTypes.h"
#include "clearance/msg/robotPubSubTypes.h"
#include "clearance/msg/statusPubSubTypes.h"
#include "clearance/msg/taskPubSubTypes.h"

namespace clearance::transport {

#define CLEARANCE_TRANSPORT_TYPE_SUPPORT(Type)                               \
  eprosima::fastdds::dds::TopicDataType* TopicTraits<msg::Type>::newType() { \
    return new msg::Type##PubSubType();                                      \
  }

CLEARANCE_TRANSPORT_TYPE_SUPPORT(RobotDescription)
CLEARANCE_TRANSPORT_TYPE_SUPPORT(RobotState)
CLEARANCE_TRANSPORT_TYPE_SUPPORT(ProximityFrame)
CLEARANCE_TRANSPORT_TYPE_SUPPORT(JointCommand)
CLEARANCE_TRANSPORT_TYPE_SUPPORT(Obstacle)
CLEARANCE_TRANSPORT_TYPE_SUPPORT(TaskCommand)
CLEARANCE_TRANSPORT_TYPE_SUPPORT(SequencerCommand)
CLEARANCE_TRANSPORT_TYPE_SUPPORT(ControllerStatus)
CLEARANCE_TRANSPORT_TYPE_SUPPORT(Health)

#undef CLEARANCE_TRANSPORT_TYPE_SUPPORT

}  // namespace clearance::transport
