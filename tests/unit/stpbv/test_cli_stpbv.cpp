// `clearance stpbv`: the file it writes is the builder's STP-BV, and its JSON says so.

#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>

#include "clearance/geometry/sch_io.hpp"
#include "clearance/geometry/stpbv_builder.hpp"
#include "shared_data.hpp"
#include "support_checks.hpp"

namespace cg = clearance::geometry;
namespace ct = clearance::testing;

TEST(CliStpBv, HullToFileAndJson) {
  CLEARANCE_REQUIRE_SHARED(hull, "models/jvrc1/convex/jvrc1/PELVIS_S-ch.txt");
  if (ct::cliPath().empty()) GTEST_SKIP() << "CLEARANCE_CLI not set";
  const std::string dir = ct::makeTempDir("cli-stpbv");
  const auto result =
      ct::runCommand(ct::cliPath() + " stpbv --hull " + hull + " --r 0.005 --R 1 --out " + dir +
                     "/p.txt --mesh " + dir + "/p.obj --json");
  ASSERT_EQ(result.exit_code, 0) << result.output;
  const auto json = nlohmann::json::parse(result.output);
  const cg::StpBv written = cg::readStpBvText(dir + "/p.txt");
  const cg::StpBv built = cg::buildStpBv(cg::readPolyhedronPoints(hull), {0.005, 1.0, true});
  EXPECT_EQ(json["patches"]["small"].get<int>(), written.smallSphereCount());
  EXPECT_EQ(json["patches"]["big"].get<int>(), written.bigSphereCount());
  EXPECT_EQ(json["patches"]["tori"].get<int>(), written.realTorusCount());
  EXPECT_DOUBLE_EQ(json["R"].get<double>(), 1.0);
  EXPECT_GT(json["volume"].get<double>(), json["hull_volume"].get<double>());
  EXPECT_NEAR(json["volume_increase"].get<double>(),
              json["volume"].get<double>() / json["hull_volume"].get<double>() - 1.0, 1e-12);
  cg::SupportHint a, b;
  for (const auto& v : ct::fibonacciDirections(1000))
    EXPECT_EQ(written.support(v, a), built.support(v, b));
  EXPECT_TRUE(std::filesystem::exists(dir + "/p.obj"));
  // Bad usage: two sources.
  EXPECT_EQ(ct::runCommand(ct::cliPath() + " stpbv --hull " + hull +
                               " --points x --r 0.005 --R 1 --out " + dir + "/q.txt",
                           true)
                .exit_code,
            2);
  std::filesystem::remove_all(dir);
}
