// Participant, Writer and Reader over real Fast DDS: two participants of one process on a private
// domain, with config/qos/test.xml.

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <fstream>
#include <map>
#include <string>
#include <thread>

#include "clearance/config/error.hpp"

#include "clearance/transport/clock.hpp"
#include "clearance/transport/error.hpp"
#include "clearance/transport/participant.hpp"
#include "clearance/transport/reader.hpp"
#include "clearance/transport/writer.hpp"
#include "shared_data.hpp"
#include "test_domain.hpp"

namespace clearance {
namespace {

using namespace std::chrono_literals;
using transport::Change;
using transport::Participant;
using transport::Reader;
using transport::StartupError;
using transport::Writer;

constexpr auto kDiscoveryTimeout = 10s;
constexpr auto kDataTimeout = 5s;

/// The message of the StartupError `make` throws ("" when none).
template <class F>
std::string startupError(F&& make) {
  try {
    make();
  } catch (const StartupError& e) {
    return e.what();
  }
  return "";
}

std::string writeFile(const std::string& name, const std::string& text) {
  const std::string path = testing::makeTempDir("qos") + "/" + name;
  std::ofstream(path) << text;
  return path;
}

msg::RobotState someState(std::uint64_t seq) {
  msg::RobotState s;
  s.seq(seq);
  s.stamp_ns(transport::monotonicNs());
  for (int i = 0; i < 7; ++i)
    s.q().push_back(0.1 * i + static_cast<double>(seq));
  for (int i = 0; i < 6; ++i)
    s.v().push_back(-0.01 * i);
  return s;
}

TEST(Transport, RobotStateArrivesUnchanged) {
  const int domain = testing::testDomain(1);
  Participant a(testing::testQosProfiles(), domain, "transport_test_writer");
  Participant b(testing::testQosProfiles(), domain, "transport_test_reader");
  EXPECT_EQ(a.domain(), domain);
  EXPECT_EQ(a.name(), "transport_test_writer");
  Writer<msg::RobotState> writer(a);
  Reader<msg::RobotState> reader(b);
  EXPECT_EQ(writer.topic(), "rt/clearance/robot_state");
  ASSERT_TRUE(writer.waitForMatch(1, kDiscoveryTimeout));
  ASSERT_TRUE(reader.waitForMatch(1, kDiscoveryTimeout));
  EXPECT_EQ(writer.matched(), 1);
  EXPECT_EQ(reader.matched(), 1);

  msg::RobotState received;
  EXPECT_FALSE(reader.take(received));  // non-blocking: nothing yet
  const msg::RobotState sent = someState(7);
  ASSERT_TRUE(writer.write(sent));
  ASSERT_TRUE(reader.waitForData(kDataTimeout));
  ASSERT_TRUE(reader.take(received));
  EXPECT_EQ(received, sent);
  EXPECT_EQ(received.seq(), 7u);
  EXPECT_EQ(received.q(), sent.q());
  EXPECT_FALSE(reader.take(received));
  EXPECT_EQ(writer.incompatibleQos(), 0u);
  EXPECT_EQ(reader.incompatibleQos(), 0u);
}

msg::Obstacle ball() {
  msg::Obstacle o;
  o.name("ball");
  o.shape(msg::SHAPE_SPHERE);
  o.radius(0.125);
  o.frame("world");
  o.pose({0.45, -0.35, 0.85, 0, 0, 0, 1});
  o.activation_distance(0.1);
  return o;
}

/// Takes the next change within kDataTimeout.
Change nextChange(Reader<msg::Obstacle>& reader, msg::Obstacle& out) {
  const auto deadline = std::chrono::steady_clock::now() + kDataTimeout;
  while (std::chrono::steady_clock::now() < deadline) {
    if (const Change c = reader.takeNext(out); c != Change::kNone) return c;
    reader.waitForData(100ms);
  }
  return Change::kNone;
}

TEST(Transport, ObstacleWrittenThenDisposed) {
  const int domain = testing::testDomain(2);
  Participant a(testing::testQosProfiles(), domain, "obstacle_writer");
  Participant b(testing::testQosProfiles(), domain, "obstacle_reader");
  Writer<msg::Obstacle> writer(a);
  std::atomic<int> callbacks{0};
  Reader<msg::Obstacle> reader(b, [&] { ++callbacks; });
  ASSERT_TRUE(writer.waitForMatch(1, kDiscoveryTimeout));
  ASSERT_TRUE(reader.waitForMatch(1, kDiscoveryTimeout));

  msg::Obstacle box = ball();
  box.name("box");
  box.shape(msg::SHAPE_BOX);
  box.half_extents({0.1, 0.2, 0.3});
  ASSERT_TRUE(writer.write(ball()));
  ASSERT_TRUE(writer.write(box));
  // Fast DDS hands instances over in its own order (changes of one instance stay in order).
  std::map<std::string, msg::Obstacle> got;
  for (int i = 0; i < 2; ++i) {
    msg::Obstacle o;
    ASSERT_EQ(nextChange(reader, o), Change::kData);
    got[o.name().to_string()] = o;
  }
  EXPECT_EQ(got["ball"], ball());
  EXPECT_EQ(got["box"], box);

  ASSERT_TRUE(writer.dispose(ball()));
  msg::Obstacle gone;
  ASSERT_EQ(nextChange(reader, gone), Change::kDisposed);
  EXPECT_EQ(gone.name(), "ball");  // the key of what was removed
  EXPECT_EQ(gone.radius(), 0.125);
  EXPECT_EQ(reader.takeNext(gone), Change::kNone);
  EXPECT_GE(callbacks.load(), 3);  // two samples and a disposal, from the listener thread
}

TEST(Transport, LateReaderGetsTheLiveObstacles) {
  const int domain = testing::testDomain(3);
  Participant a(testing::testQosProfiles(), domain, "obstacle_writer");
  Writer<msg::Obstacle> writer(a);
  ASSERT_TRUE(writer.write(ball()));
  // Transient-local: a reader that joins afterwards still gets the obstacle.
  Participant b(testing::testQosProfiles(), domain, "late_reader");
  Reader<msg::Obstacle> reader(b);
  msg::Obstacle got;
  ASSERT_EQ(nextChange(reader, got), Change::kData);
  EXPECT_EQ(got.name(), "ball");
}

TEST(Transport, ReaderTellsItsOwnProcessSamplesFromOthers) {
  // `pub obstacle` waits for the world keeper's echo: a sample of its own writer must not count.
  const int domain = testing::testDomain(13);
  Participant a(testing::testQosProfiles(), domain, "own");
  Participant b(testing::testQosProfiles(), domain, "other");
  Writer<msg::Obstacle> own_writer(a);
  Reader<msg::Obstacle> reader(a);
  Writer<msg::Obstacle> other_writer(b);
  ASSERT_TRUE(reader.waitForMatch(2, kDiscoveryTimeout));
  ASSERT_TRUE(own_writer.write(ball()));
  msg::Obstacle got;
  ASSERT_EQ(nextChange(reader, got), Change::kData);
  EXPECT_FALSE(reader.lastFromOtherParticipant());
  msg::Obstacle box = ball();
  box.name("box");
  ASSERT_TRUE(other_writer.write(box));
  ASSERT_EQ(nextChange(reader, got), Change::kData);
  EXPECT_EQ(got.name(), "box");
  EXPECT_TRUE(reader.lastFromOtherParticipant());
}

// Every topic's writer and reader profiles of test.xml fit each other (no incompatible QoS).
template <class Msg>
void expectTopicMatches(Participant& a, Participant& b) {
  Writer<Msg> writer(a);
  Reader<Msg> reader(b);
  EXPECT_TRUE(writer.waitForMatch(1, kDiscoveryTimeout)) << writer.topic();
  EXPECT_TRUE(reader.waitForMatch(1, kDiscoveryTimeout)) << reader.topic();
  EXPECT_EQ(writer.incompatibleQos(), 0u) << writer.topic();
  EXPECT_EQ(reader.incompatibleQos(), 0u) << reader.topic();
}

TEST(Transport, EveryTopicsProfilesMatch) {
  const int domain = testing::testDomain(4);
  Participant a(testing::testQosProfiles(), domain, "all_writers");
  Participant b(testing::testQosProfiles(), domain, "all_readers");
  expectTopicMatches<msg::RobotDescription>(a, b);
  expectTopicMatches<msg::RobotState>(a, b);
  expectTopicMatches<msg::ProximityFrame>(a, b);
  expectTopicMatches<msg::JointCommand>(a, b);
  expectTopicMatches<msg::Obstacle>(a, b);
  expectTopicMatches<msg::TaskCommand>(a, b);
  expectTopicMatches<msg::SequencerCommand>(a, b);
  expectTopicMatches<msg::ControllerStatus>(a, b);
  expectTopicMatches<msg::Health>(a, b);
}

// A reliable reader cannot take a best-effort writer: both sides count the refusal.
TEST(Transport, IncompatibleQosIsCounted) {
  const int domain = testing::testDomain(5);
  Participant a(testing::testQosProfiles(), domain, "best_effort_writer");
  Participant b(testing::testQosProfiles(), domain, "reliable_reader");
  const std::string topic = transport::topicName("qos_mismatch");
  Writer<msg::Health> writer(a, topic, "health_writer");             // best-effort
  Reader<msg::Health> reader(b, topic, "controller_status_reader");  // reliable
  const auto deadline = std::chrono::steady_clock::now() + kDiscoveryTimeout;
  while ((writer.incompatibleQos() == 0 || reader.incompatibleQos() == 0) &&
         std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(10ms);  // polling a counter, bounded by the timeout
  EXPECT_GE(writer.incompatibleQos(), 1u);
  EXPECT_GE(reader.incompatibleQos(), 1u);
  EXPECT_EQ(writer.matched(), 0);
}

TEST(TransportStartup, MissingProfileFileIsNamed) {
  const std::string error =
      startupError([] { Participant p("/nonexistent/clearance-qos.xml", 0, "x"); });
  EXPECT_NE(error.find("/nonexistent/clearance-qos.xml"), std::string::npos) << error;
  EXPECT_NE(error.find("no such file"), std::string::npos) << error;
  EXPECT_NE(error.find("clearance_participant"), std::string::npos) << error;
}

TEST(TransportStartup, MalformedProfileFileIsNamed) {
  const std::string path = writeFile("broken.xml", "<dds><profiles><participant profile_name=");
  const std::string error = startupError([&] { Participant p(path, 0, "x"); });
  EXPECT_NE(error.find(path + ":1: not well-formed XML"), std::string::npos) << error;
  EXPECT_NE(error.find("clearance_participant"), std::string::npos) << error;
}

TEST(TransportStartup, MissingParticipantProfileIsNamed) {
  const std::string path = writeFile(
      "other.xml",
      "<?xml version=\"1.0\"?>\n<dds xmlns=\"http://www.eprosima.com/XMLSchemas/"
      "fastRTPS_Profiles\">\n  <profiles>\n    <participant profile_name=\"someone_else\">\n"
      "      <rtps/>\n    </participant>\n  </profiles>\n</dds>\n");
  const std::string error = startupError([&] { Participant p(path, 0, "x"); });
  EXPECT_NE(error.find(path), std::string::npos) << error;
  EXPECT_NE(error.find("no participant profile clearance_participant"), std::string::npos) << error;
}

// Fast DDS would keep the first file's profiles of the same names: a second file is refused.
TEST(TransportStartup, OneProfileFilePerProcess) {
  Participant p(testing::testQosProfiles(), testing::testDomain(9), "first_file");
  Participant same_file(testing::testQosProfiles(), testing::testDomain(9), "same_file");
  const std::string shipped = testing::sourceDir() + "/config/qos/clearance.xml";
  const std::string error = startupError([&] { Participant q(shipped, 0, "second_file"); });
  EXPECT_NE(error.find(shipped + ": this process already uses " + testing::testQosProfiles()),
            std::string::npos)
      << error;
}

TEST(TransportStartup, MissingEndpointProfileIsNamed) {
  Participant p(testing::testQosProfiles(), testing::testDomain(6), "missing_profiles");
  const std::string topic = transport::topicName("robot_state");
  std::string error = startupError([&] { Writer<msg::RobotState> w(p, topic, "no_such_writer"); });
  EXPECT_NE(error.find("'no_such_writer'"), std::string::npos) << error;
  EXPECT_NE(error.find("config/qos/test.xml"), std::string::npos) << error;
  error = startupError([&] { Reader<msg::RobotState> r(p, topic, "no_such_reader"); });
  EXPECT_NE(error.find("'no_such_reader'"), std::string::npos) << error;
  EXPECT_NE(error.find(topic), std::string::npos) << error;
  // The participant is still usable after a refusal.
  EXPECT_NO_THROW(Writer<msg::RobotState> w(p));
}

TEST(TransportStartup, OneTopicOneType) {
  Participant p(testing::testQosProfiles(), testing::testDomain(7), "topic_types");
  Writer<msg::RobotState> states(p);
  const std::string error =
      startupError([&] { Writer<msg::JointCommand> w(p, states.topic(), "joint_command_writer"); });
  EXPECT_NE(error.find("clearance::msg::RobotState"), std::string::npos) << error;
}

TEST(TransportStartup, FromTheDeploymentsDdsSection) {
  config::DdsConfig dds;
  dds.qos_profiles = testing::testQosProfiles();
  dds.domain = testing::testDomain(8);
  Participant p(dds, std::nullopt, "from_config");
  EXPECT_EQ(p.domain(), dds.domain);
  EXPECT_EQ(p.qosProfiles(), testing::testQosProfiles());
  EXPECT_THROW({ Participant bad(dds, 300, "bad_domain"); }, config::ConfigError);
  EXPECT_NE(startupError([] {
              Participant bad(testing::testQosProfiles(), 233, "x");
            }).find("DDS domain 233 is not in [0, 232]"),
            std::string::npos);
}

}  // namespace
}  // namespace clearance
