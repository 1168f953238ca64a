// The shipped QoS profile files against the topic table (DESIGN.md, "DDS interface"), as Fast DDS
// itself parses them: a misspelt tag that Fast DDS ignores would leave a default in place.

#include <fastrtps/attributes/ParticipantAttributes.h>
#include <fastrtps/attributes/PublisherAttributes.h>
#include <fastrtps/attributes/SubscriberAttributes.h>
#include <fastrtps/xmlparser/XMLProfileManager.h>
#include <gtest/gtest.h>

#include <cstdint>
#include <string>

#include "shared_data.hpp"

namespace clearance {
namespace {

namespace dds = eprosima::fastdds::dds;
namespace xml = eprosima::fastrtps::xmlparser;

struct TopicQos {
  const char* name;
  bool reliable;
  bool transient_local;
  std::int32_t depth;
  std::uint32_t deadline_ns;   // 0: none
  std::int32_t max_instances;  // 0: Fast DDS's default
  bool asynchronous;           // the writer: a loop writes it every cycle
};

// 15 ms = 3 periods of the 200 Hz loop.
// clang-format off
constexpr TopicQos kTable[] = {
    // name                 reliable  transient  depth  deadline  instances  asynchronous
    {"robot_description",   true,     true,      1,     0,        0,         false},
    {"robot_state",         false,    false,     1,     15000000, 0,         true},
    {"proximity",           false,    false,     1,     15000000, 0,         true},
    {"joint_command",       false,    false,     1,     15000000, 0,         true},
    {"obstacles",           true,     true,      1,     0,        4096,      false},
    {"task_command",        true,     false,     32,    0,        0,         false},
    {"sequencer_command",   true,     false,     8,     0,        0,         false},
    {"controller_status",   true,     false,     8,     0,        0,         true},
    {"health",              false,    false,     8,     0,        0,         false},  // 4 services, one instance
};
// clang-format on

template <class Qos, class Topic>
void expectTable(const TopicQos& t, const Qos& qos, const Topic& topic, const std::string& what) {
  EXPECT_EQ(qos.m_reliability.kind,
            t.reliable ? dds::RELIABLE_RELIABILITY_QOS : dds::BEST_EFFORT_RELIABILITY_QOS)
      << what;
  EXPECT_EQ(qos.m_durability.kind,
            t.transient_local ? dds::TRANSIENT_LOCAL_DURABILITY_QOS : dds::VOLATILE_DURABILITY_QOS)
      << what;
  EXPECT_EQ(topic.historyQos.kind, dds::KEEP_LAST_HISTORY_QOS) << what;
  EXPECT_EQ(topic.historyQos.depth, t.depth) << what;
  if (t.deadline_ns) {
    EXPECT_EQ(qos.m_deadline.period.seconds, 0) << what;
    EXPECT_EQ(qos.m_deadline.period.nanosec, t.deadline_ns) << what;
  } else {
    EXPECT_EQ(qos.m_deadline.period, eprosima::fastrtps::c_TimeInfinite) << what;
  }
  if (t.max_instances) {
    EXPECT_EQ(topic.resourceLimitsQos.max_instances, t.max_instances) << what;
    EXPECT_EQ(topic.resourceLimitsQos.max_samples_per_instance, 1) << what;
  }
  EXPECT_EQ(qos.data_sharing.kind(), dds::OFF) << what;
}

/// Loads one file into an empty registry (Fast DDS keeps one per process).
void load(const std::string& file) {
  xml::XMLProfileManager::DeleteInstance();
  ASSERT_EQ(xml::XMLProfileManager::loadXMLFile(file), xml::XMLP_ret::XML_OK) << file;
}

void expectEndpointsFollowTheTable(const std::string& file) {
  for (const auto& t : kTable) {
    eprosima::fastrtps::PublisherAttributes writer;
    ASSERT_EQ(
        xml::XMLProfileManager::fillPublisherAttributes(std::string(t.name) + "_writer", writer),
        xml::XMLP_ret::XML_OK)
        << file << ": " << t.name << "_writer";
    expectTable(t, writer.qos, writer.topic, file + ": " + t.name + "_writer");
    EXPECT_EQ(writer.qos.m_publishMode.kind,
              t.asynchronous ? dds::ASYNCHRONOUS_PUBLISH_MODE : dds::SYNCHRONOUS_PUBLISH_MODE)
        << file << ": " << t.name << "_writer";
    eprosima::fastrtps::SubscriberAttributes reader;
    ASSERT_EQ(
        xml::XMLProfileManager::fillSubscriberAttributes(std::string(t.name) + "_reader", reader),
        xml::XMLP_ret::XML_OK)
        << file << ": " << t.name << "_reader";
    expectTable(t, reader.qos, reader.topic, file + ": " + t.name + "_reader");
  }
}

TEST(QosProfiles, ShippedFileFollowsTheTopicTable) {
  const std::string file = testing::sourceDir() + "/config/qos/clearance.xml";
  load(file);
  eprosima::fastrtps::ParticipantAttributes participant;
  ASSERT_EQ(xml::XMLProfileManager::fillParticipantAttributes("clearance_participant", participant),
            xml::XMLP_ret::XML_OK);
  EXPECT_TRUE(participant.rtps.useBuiltinTransports);  // shared memory + UDPv4, multicast discovery
  expectEndpointsFollowTheTable(file);
}

TEST(QosProfiles, TestFileHasTheSameEndpointsOnTheLoopback) {
  const std::string file = testing::sourceDir() + "/config/qos/test.xml";
  load(file);
  eprosima::fastrtps::ParticipantAttributes participant;
  ASSERT_EQ(xml::XMLProfileManager::fillParticipantAttributes("clearance_participant", participant),
            xml::XMLP_ret::XML_OK);
  EXPECT_FALSE(participant.rtps.useBuiltinTransports);
  EXPECT_EQ(participant.rtps.userTransports.size(), 2u);  // UDPv4 on 127.0.0.1, shared memory
  EXPECT_TRUE(participant.rtps.builtin.metatrafficMulticastLocatorList.empty());
  ASSERT_EQ(participant.rtps.builtin.metatrafficUnicastLocatorList.size(), 1u);
  ASSERT_EQ(participant.rtps.builtin.initialPeersList.size(), 1u);
  EXPECT_EQ(eprosima::fastrtps::rtps::IPLocator::toIPv4string(
                *participant.rtps.builtin.initialPeersList.begin()),
            "127.0.0.1");
  expectEndpointsFollowTheTable(file);
}

}  // namespace
}  // namespace clearance
