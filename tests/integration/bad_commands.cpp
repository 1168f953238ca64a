// clearance_bad_commands QOS_FILE DOMAIN WAIT_FOR_TASK
//
// Another DDS app in a running system, sending what a buggy client would: once the controller's
// status lists the task WAIT_FOR_TASK, it publishes one malformed task command every 20 ms
// (values the CLI would refuse before sending: NaN, infinity, unknown names, a level or gain out
// of range, a duplicate name) and an obstacle whose pose quaternion is off unit norm. Prints
//   REPLY <request_id> accepted|refused <reason>
// for each command as controller_status echoes it, and
//   OBSTACLE bad_quaternion absent|present
// after watching proximity's frames for 1 s. Exit 0 when every command got its reply, 1 when
// some did not within 10 s, 2 when DDS cannot start.

#include <sys/prctl.h>

#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <limits>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "clearance/transport/error.hpp"
#include "clearance/transport/participant.hpp"
#include "clearance/transport/reader.hpp"
#include "clearance/transport/writer.hpp"

namespace {

using namespace clearance;
using Clock = std::chrono::steady_clock;

struct BadCommand {
  std::string id;
  std::function<void(msg::TaskSpec&)> spoil;  // applied to a valid posture push
};

msg::TaskCommand postureCommand(const std::string& id) {
  msg::TaskCommand c;
  c.request_id(id);
  c.op(msg::TASK_PUSH);
  c.spec().name(id);
  c.spec().task_type("posture");
  c.spec().level(4);
  c.spec().target().kind(msg::TARGET_REFERENCE);
  return c;
}

int run(const std::string& qos_file, int domain, const std::string& wait_for) {
  transport::Participant participant(qos_file, domain, "bad_commands");
  transport::Writer<msg::TaskCommand> commands(participant);
  transport::Writer<msg::Obstacle> obstacles(participant);
  transport::Reader<msg::ControllerStatus> statuses(participant);
  transport::Reader<msg::ProximityFrame> frames(participant);

  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  const std::vector<BadCommand> bad = {
      {"bad-type", [](msg::TaskSpec& s) { s.task_type("teleport"); }},
      {"bad-frame",
       [](msg::TaskSpec& s) {
         s.task_type("position");
         s.frame("tail");
         s.target().kind(msg::TARGET_CURRENT);
       }},
      {"bad-pair",
       [](msg::TaskSpec& s) {
         s.task_type("distance");
         s.pair_a("right_gripper");
         s.pair_b("unicorn");
         s.distance_target(0.05);
       }},
      {"bad-nan-gain",
       [nan](msg::TaskSpec& s) {
         s.has_gain(true);
         s.gain(nan);
       }},
      {"bad-inf-target",
       [inf](msg::TaskSpec& s) {
         s.task_type("position");
         s.frame("right_gripper");
         s.target().kind(msg::TARGET_ABSOLUTE);
         s.target().position({inf, 0.0, 0.5});
       }},
      {"bad-level", [](msg::TaskSpec& s) { s.level(9); }},
      {"bad-zero-gain",
       [](msg::TaskSpec& s) {
         s.has_gain(true);
         s.gain(0.0);
       }},
      {"bad-negative-gain",
       [](msg::TaskSpec& s) {
         s.has_gain(true);
         s.gain(-1.0);
       }},
      {"bad-duplicate", [](msg::TaskSpec& s) { s.name("posture"); }},
  };

  // The system is running and the named task is in its stack.
  msg::ControllerStatus status;
  const auto deadline = Clock::now() + std::chrono::seconds(20);
  bool found = false;
  while (!found && Clock::now() < deadline) {
    statuses.waitForData(std::chrono::milliseconds(50));
    while (statuses.take(status))
      for (const auto& t : status.tasks())
        if (t.name().to_string() == wait_for) found = true;
  }
  if (!found) {
    std::fprintf(stderr, "bad_commands: the task '%s' never showed in controller_status\n",
                 wait_for.c_str());
    return 1;
  }
  commands.waitForMatch(1, std::chrono::seconds(5));

  std::set<std::string> waiting;
  for (const BadCommand& b : bad) {
    msg::TaskCommand c = postureCommand(b.id);
    b.spoil(c.spec());
    commands.write(c);
    waiting.insert(b.id);
    std::this_thread::sleep_for(std::chrono::milliseconds(20));  // a client's pace, not a burst
  }
  msg::Obstacle obstacle;
  obstacle.name("bad_quaternion");
  obstacle.shape(msg::SHAPE_SPHERE);
  obstacle.radius(0.05);
  obstacle.frame("world");
  obstacle.pose({0.5, 0.0, 1.0, 0.0, 0.0, 0.0, 1.1});  // |q| = 1.1
  obstacles.write(obstacle);

  // Replies (the status carries the last 16; each is printed once).
  const auto reply_deadline = Clock::now() + std::chrono::seconds(10);
  while (!waiting.empty() && Clock::now() < reply_deadline) {
    statuses.waitForData(std::chrono::milliseconds(50));
    while (statuses.take(status))
      for (const auto& r : status.replies()) {
        const std::string id = r.request_id().to_string();
        if (!waiting.erase(id)) continue;
        std::printf("REPLY %s %s %s\n", id.c_str(), r.accepted() ? "accepted" : "refused",
                    r.reason().to_string().c_str());
      }
  }
  for (const std::string& id : waiting)
    std::printf("NO REPLY %s\n", id.c_str());

  // The obstacle never enters proximity's world.
  bool present = false;
  msg::ProximityFrame frame;
  const auto watch_end = Clock::now() + std::chrono::seconds(1);
  while (Clock::now() < watch_end) {
    frames.waitForData(std::chrono::milliseconds(50));
    while (frames.take(frame))
      for (const auto& n : frame.obstacle_names())
        if (n.to_string() == "bad_quaternion") present = true;
  }
  std::printf("OBSTACLE bad_quaternion %s\n", present ? "present" : "absent");
  std::fflush(stdout);
  return waiting.empty() ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 4) {
    std::fprintf(stderr, "usage: %s QOS_FILE DOMAIN WAIT_FOR_TASK\n", argv[0]);
    return 2;
  }
  prctl(PR_SET_PDEATHSIG, SIGTERM);  // a test that dies must not leave us running
  try {
    return run(argv[1], std::atoi(argv[2]), argv[3]);
  } catch (const clearance::transport::StartupError& e) {
    std::fprintf(stderr, "bad_commands: %s\n", e.what());
    return 2;
  }
}
