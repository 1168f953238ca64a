// The binary STP-BV layout of the body cache: what it writes reads back bit for bit (the text
// layout of both is the same bytes, and so is the support), and a file that is not one, another
// version, truncated or damaged is refused naming the file and what was wrong.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string>
#include <vector>

#include "clearance/geometry/error.hpp"
#include "clearance/geometry/sch_io.hpp"
#include "clearance/geometry/stpbv_binary.hpp"
#include "clearance/geometry/stpbv_builder.hpp"
#include "shared_data.hpp"
#include "support_checks.hpp"

namespace cg = clearance::geometry;
namespace ct = clearance::testing;

namespace {

void spit(const std::string& path, const std::string& bytes) {
  std::ofstream(path, std::ios::binary | std::ios::trunc) << bytes;
}

std::vector<Eigen::Vector3d> box() {
  std::vector<Eigen::Vector3d> points;
  for (int i = 0; i < 8; ++i)
    points.emplace_back(i & 1 ? 0.1 : -0.1, i & 2 ? 0.03 : -0.03, i & 4 ? 0.07 : -0.07);
  return points;
}

void expectRefused(const std::string& path, const std::string& fragment) {
  try {
    cg::readStpBvBinary(path);
    ADD_FAILURE() << "expected an error naming '" << fragment << "'";
  } catch (const cg::GeometryError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(path), std::string::npos) << what;
    EXPECT_NE(what.find(fragment), std::string::npos) << what;
  }
}

}  // namespace

TEST(StpBvBinary, ReadsBackBitForBit) {
  std::vector<std::vector<Eigen::Vector3d>> shapes = {box()};
  if (const auto hull = ct::sharedFile("models/jvrc1/convex/jvrc1/WAIST_Y_S-ch.txt"))
    shapes.push_back(cg::readPolyhedronPoints(*hull));
  const std::string dir = ct::makeTempDir("stpbv-binary");
  for (const auto& points : shapes) {
    const cg::StpBv built = cg::buildStpBv(points, {0.005, 1.0, true});
    cg::writeStpBvBinary(built.description(), dir + "/a.stpbv");
    const cg::StpBv read(cg::readStpBvBinary(dir + "/a.stpbv"));
    // The text layout writes 17 significant digits: equal text is equal doubles.
    cg::writeStpBvText(built, dir + "/built.txt");
    cg::writeStpBvText(read, dir + "/read.txt");
    EXPECT_EQ(ct::slurp(dir + "/built.txt"), ct::slurp(dir + "/read.txt"));
    EXPECT_EQ(built.mergedBigSphereCount(), read.mergedBigSphereCount());
    cg::SupportHint h1, h2;
    for (const auto& v : ct::fibonacciDirections(2000))
      EXPECT_EQ(built.support(v, h1), read.support(v, h2));
  }
  std::filesystem::remove_all(dir);
}

TEST(StpBvBinary, RefusesWhatIsNotAGoodFileNamingWhy) {
  const std::string dir = ct::makeTempDir("stpbv-binary-bad");
  const cg::StpBv built = cg::buildStpBv(box(), {0.005, 1.0, true});
  const std::string good = dir + "/good.stpbv";
  cg::writeStpBvBinary(built.description(), good);
  const std::string bytes = ct::slurp(good);

  cg::writeStpBvText(built, dir + "/text.stpbv");
  expectRefused(dir + "/text.stpbv", "no CLRSTPB header");

  std::string other = bytes;
  other[8] = 7;  // the version, first byte after the magic
  spit(dir + "/version.stpbv", other);
  expectRefused(dir + "/version.stpbv", "version 7, expected 1");

  std::string damaged = bytes;
  damaged[bytes.size() / 2] = static_cast<char>(damaged[bytes.size() / 2] ^ 0x10);
  spit(dir + "/damaged.stpbv", damaged);
  expectRefused(dir + "/damaged.stpbv", "hash does not match");

  spit(dir + "/truncated.stpbv", bytes.substr(0, bytes.size() - 40));
  expectRefused(dir + "/truncated.stpbv", "not a valid STP-BV binary file");

  expectRefused(dir + "/missing.stpbv", "cannot open");
  std::filesystem::remove_all(dir);
}
