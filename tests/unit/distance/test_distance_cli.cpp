// `clearance distance`: JSON output, --poses runs, and refusal of bad shapes and poses (exit 2).

#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "../../common/shared_data.hpp"

namespace clearance::testing {
namespace {

CommandResult distance(const std::string& arguments, bool merge_stderr = false) {
  return runCommand(cliPath() + " distance " + arguments, merge_stderr);
}

TEST(DistanceCli, SphereBoxJson) {
  const auto r = distance("--a sphere:0.1 --b box:0.2,0.4,0.6 --pose-b \"0.5 0 0 0 0 0 1\" --json");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto j = nlohmann::json::parse(r.output);
  EXPECT_NEAR(j["distance"].get<double>(), 0.3, 1e-12);
  EXPECT_NEAR(j["point_a"][0].get<double>(), 0.1, 1e-12);
  EXPECT_NEAR(j["point_b"][0].get<double>(), 0.4, 1e-12);
  EXPECT_NEAR(j["normal"][0].get<double>(), -1.0, 1e-12);
}

TEST(DistanceCli, CapsuleOverlapIsNegative) {
  const auto r =
      distance("--a capsule:0.05,0.4 --b sphere:0.1 --pose-b \"0.1 0 0.1 0 0 0 1\" --json");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NEAR(nlohmann::json::parse(r.output)["distance"].get<double>(), -0.05, 1e-12);
}

TEST(DistanceCli, PosesFileGivesOneLinePerQueryAndTimings) {
  const std::string dir = makeTempDir("distance-cli");
  const std::string path = dir + "/poses.txt";
  {
    std::ofstream out(path);
    out << "# x y z qx qy qz qw (a) then (b)\n";
    for (int i = 0; i < 50; ++i)
      out << "0 0 0 0 0 0 1 " << 0.5 + 0.001 * i << " 0 0 0 0 0 1\n";
  }
  const auto r = distance("--a box:0.2,0.2,0.2 --b sphere:0.1 --poses " + path + " --json");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  std::istringstream lines(r.output);
  std::string line;
  int count = 0;
  nlohmann::json last;
  while (std::getline(lines, line)) {
    last = nlohmann::json::parse(line);
    if (last.contains("distance")) {
      EXPECT_NEAR(last["distance"].get<double>(), 0.3 + 0.001 * count, 1e-12);
      ++count;
    }
  }
  EXPECT_EQ(count, 50);
  EXPECT_TRUE(last.contains("median_us") && last.contains("p99_us")) << last.dump();
}

TEST(DistanceCli, HullAndStpBvFiles) {
  const auto hull = sharedFile("models/jvrc1/convex/jvrc1/NECK_P_S-ch.txt");
  const auto stpbv = sharedFile("data/sch-reference/jvrc1/NECK_P_S.txt");
  if (!hull || !stpbv) GTEST_SKIP() << "shared data not found";
  const auto h = distance("--a " + *hull + " --b sphere:0.05 --pose-b \"0.5 0 0 0 0 0 1\" --json");
  const auto s = distance("--a " + *stpbv + " --b sphere:0.05 --pose-b \"0.5 0 0 0 0 0 1\" --json");
  ASSERT_EQ(h.exit_code, 0) << h.output;
  ASSERT_EQ(s.exit_code, 0) << s.output;
  const double dh = nlohmann::json::parse(h.output)["distance"].get<double>();
  const double ds = nlohmann::json::parse(s.output)["distance"].get<double>();
  // The STP-BV contains the hull grown by r = 5 mm.
  EXPECT_LE(ds, dh - 0.005 + 1e-6);
  EXPECT_GT(ds, dh - 0.05);
}

TEST(DistanceCli, RefusesBadInputWithExitCode2) {
  for (const std::string& arguments :
       {std::string("--a sphere:-1 --b sphere:1"), std::string("--a box:1,1 --b sphere:1"),
        std::string("--a capsule:x,1 --b sphere:1"), std::string("--a nofile.txt --b sphere:1"),
        std::string("--a sphere:1 --b sphere:1 --pose-a \"0 0 0 0 0 0 1.001\""),
        std::string("--a sphere:1 --b sphere:1 --pose-b \"0 0 0\""), std::string("--b sphere:1")}) {
    const auto r = distance(arguments, true);
    EXPECT_EQ(r.exit_code, 2) << arguments << ": " << r.output;
    EXPECT_FALSE(r.output.empty()) << arguments;
  }
  const auto r = distance("--a sphere:1 --b sphere:1 --pose-a \"0 0 0 0 0 0 1.001\"", true);
  EXPECT_NE(r.output.find("quaternion"), std::string::npos) << r.output;
}

}  // namespace
}  // namespace clearance::testing
