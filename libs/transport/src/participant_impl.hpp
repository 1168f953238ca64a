#pragma once
// What writers and readers need of their participant (private to the library).

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>

#include <map>
#include <mutex>
#include <string>

namespace clearance::transport::detail {

/// Makes a new type support object (TopicTraits<Msg>::newType).
using NewTopicDataType = eprosima::fastdds::dds::TopicDataType* (*)();

struct ParticipantImpl {
  std::string qos_profiles;
  int domain = 0;
  std::string name;
  eprosima::fastdds::dds::DomainParticipant* participant = nullptr;
  // Both create their endpoints disabled: a writer or reader is enabled once its listener can
  // take callbacks (WriterCore, ReaderCore).
  eprosima::fastdds::dds::Publisher* publisher = nullptr;
  eprosima::fastdds::dds::Subscriber* subscriber = nullptr;

  std::mutex mutex;  // guards topics and endpoints
  std::map<std::string, eprosima::fastdds::dds::Topic*> topics;
  int endpoints = 0;  // live writers and readers

  /// The topic `topic_name` of the type `new_type` makes, created (and the type registered) on
  /// first use. Throws StartupError when the topic exists with another type.
  eprosima::fastdds::dds::Topic* topic(const std::string& topic_name, NewTopicDataType new_type);
  void endpointCreated();
  void endpointDeleted();

  /// "profile P of F" for messages.
  std::string describeProfile(const std::string& profile) const;
};

}  // namespace clearance::transport::detail
