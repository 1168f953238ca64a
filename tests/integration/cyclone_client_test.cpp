// An app written with Cyclone DDS (cyclone_client.c, C, types from `idlc -l c`) against the four
// Fast DDS services: its obstacle reaches proximity's frames, its valid task command is accepted,
// its malformed one (unknown task type) and its NaN gain (only DDS can send one) are refused with
// their reasons. Cyclone speaks UDP only: its CYCLONEDDS_URI keeps it on the loopback with
// unicast peers, as config/qos/test.xml keeps the Fast DDS side.
#include <gtest/gtest.h>
#include <signal.h>

#include <cstdlib>
#include <fstream>

#include "service_harness.hpp"

namespace clearance {
namespace {

using nlohmann::json;
using testing::Services;

class CycloneClient : public ::testing::Test {
 protected:
  void TearDown() override { testing::runCommand("fastdds shm clean"); }
};

/// Loopback, no multicast; the peers are the default ports of participant indices 0..60 of the
/// domain (the Fast DDS services take ids 0..N); our own index stays below 64, the range
/// test.xml's initial peers probe.
std::string writeCycloneConfig(const std::string& dir) {
  const std::string path = dir + "/cyclonedds.xml";
  std::ofstream out(path);
  out << "<CycloneDDS><Domain id=\"any\"><General><Interfaces>"
         "<NetworkInterface address=\"127.0.0.1\"/></Interfaces>"
         "<AllowMulticast>false</AllowMulticast></General>"
         "<Discovery><ParticipantIndex>auto</ParticipantIndex>"
         "<MaxAutoParticipantIndex>60</MaxAutoParticipantIndex>"
         "<Peers><Peer address=\"127.0.0.1\"/></Peers></Discovery></Domain></CycloneDDS>\n";
  return path;
}

TEST_F(CycloneClient, CycloneAppPublishesObstacleAndTaskCommandsAndReadsTheReplies) {
  const int domain = testing::testDomain(35);
  const std::string deployment = testing::sourceDir() + "/config/deployments/humanoid.yaml";
  const std::string dir = testing::makeTempDir("cyclone-client");
  Services services(domain, deployment, testing::writeHoldScenario(dir), dir);
  std::string why;
  ASSERT_TRUE(services.startAll(why)) << why;
  ASSERT_TRUE(services.waitAlive(why)) << why;

  // The child inherits the environment (Child::start copies environ).
  ::setenv("CYCLONEDDS_URI", ("file://" + writeCycloneConfig(dir)).c_str(), 1);
  testing::Child client;
  const std::string log = dir + "/cyclone_client.log";
  // Lingers up to 20 s after its replies, holding the obstacle's writer, until SIGTERM.
  ASSERT_TRUE(client.start({CLEARANCE_CYCLONE_CLIENT, std::to_string(domain), "20"}, domain, log));
  const auto deadline = testing::SteadyClock::now() + std::chrono::seconds(20);
  while (testing::SteadyClock::now() < deadline && client.running() &&
         testing::readFile(log).find("DONE ") == std::string::npos)
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  const bool done = testing::readFile(log).find("DONE ") != std::string::npos;

  // The obstacle is in proximity's world: its name in a frame's obstacle_names.
  bool named = false;
  std::string last_frame;
  if (done) {
    const std::string env = testing::shellEnv(domain);
    const auto until = testing::SteadyClock::now() + std::chrono::seconds(6);
    while (!named && testing::SteadyClock::now() < until) {
      const auto r = testing::runCommand(env + testing::cli() + " echo proximity --config " +
                                         deployment + " --count 1 --timeout 3");
      for (const auto& f : testing::jsonLines(r.output)) {
        last_frame = f.dump().substr(0, 400);
        for (const auto& n : f["obstacle_names"])
          named = named || n == "cyclone_sphere";
      }
    }
  }

  if (client.running()) ::kill(client.pid(), SIGTERM);
  int code = client.wait(std::chrono::milliseconds(5000));
  if (client.running()) {
    client.kill9();
    code = -1;
  }
  const std::string out = testing::readFile(log);
  std::cout << "cyclone client output:\n" << out;
  ASSERT_TRUE(done) << "the Cyclone client never finished: " << out;
  EXPECT_EQ(code, 0) << out;
  EXPECT_NE(out.find("REPLY valid cyclone-"), std::string::npos) << out;
  EXPECT_NE(out.find("-valid accepted"), std::string::npos) << out;
  // Refused with a non-empty reason: the controller names the unknown type.
  const auto bad = out.find("-malformed refused: ");
  ASSERT_NE(bad, std::string::npos) << out;
  const std::string reason = out.substr(bad + 20, out.find('\n', bad) - bad - 20);
  EXPECT_FALSE(reason.empty()) << out;
  EXPECT_NE(reason.find("teleport"), std::string::npos) << reason;
  const auto nan = out.find("-nan_gain refused: ");
  ASSERT_NE(nan, std::string::npos) << out;
  EXPECT_NE(out.find("finite", nan), std::string::npos) << out;
  EXPECT_TRUE(named) << "cyclone_sphere never in proximity's obstacle_names; last frame: "
                     << last_frame;
}

}  // namespace
}  // namespace clearance
