// File formats: the reference library's sample files load, what we write reads back bit for bit,
// polyhedron files give their hull vertices, and errors say where and what.

#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "clearance/geometry/convex_hull.hpp"
#include "clearance/geometry/error.hpp"
#include "clearance/geometry/sch_io.hpp"
#include "clearance/geometry/stpbv_builder.hpp"
#include "shared_data.hpp"
#include "support_checks.hpp"

namespace cg = clearance::geometry;
namespace ct = clearance::testing;

namespace {

bool sameBits(double a, double b) {
  return std::memcmp(&a, &b, sizeof a) == 0;
}
bool sameBits(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return sameBits(a.x(), b.x()) && sameBits(a.y(), b.y()) && sameBits(a.z(), b.z());
}

}  // namespace

TEST(SchIo, ReferenceSamplesLoadWithTheirCounts) {
  struct Sample {
    const char* file;
    int small, big, tori, real;
  };
  // Counts from ../shared/data/sch/README.md.
  for (const Sample& s : {Sample{"sample_stpbv1.txt", 42, 80, 120, 120},
                          Sample{"sample_stpbv2.txt", 55, 106, 159, 159},
                          Sample{"sample_stp_p.txt", 169, 334, 501, 484}}) {
    SCOPED_TRACE(s.file);
    CLEARANCE_REQUIRE_SHARED(path, std::string("data/sch/") + s.file);
    const cg::StpBv stpbv = cg::readStpBvText(path);
    EXPECT_EQ(stpbv.smallSphereCount(), s.small);
    EXPECT_EQ(stpbv.bigSphereCount(), s.big);
    EXPECT_EQ(stpbv.realTorusCount() + stpbv.degenerateTorusCount(), s.tori);
    EXPECT_EQ(stpbv.realTorusCount(), s.real);
    // With 6-7 significant digits the patches (big-sphere centres R away) meet up to about
    // 1e-6 R: the support is a support function to that tolerance, and the walk agrees with the
    // brute force.
    const double tolerance = 1e-5 * std::max(1.0, stpbv.bigRadius());
    const auto directions = ct::fibonacciDirections(3000);
    std::vector<Eigen::Vector3d> supports;
    cg::SupportHint hint;
    for (const auto& v : directions) {
      const Eigen::Vector3d walked = stpbv.coreSupport(v, hint);
      EXPECT_LE((walked - stpbv.coreSupportBruteForce(v)).norm(), tolerance);
      supports.push_back(walked);
    }
    for (std::size_t i = 0; i < directions.size(); i += 7)
      for (std::size_t j = 0; j < directions.size(); j += 5)
        ASSERT_GE(directions[i].dot(supports[i]), directions[i].dot(supports[j]) - tolerance);
  }
}

TEST(SchIo, WrittenFilesReadBackBitForBit) {
  CLEARANCE_REQUIRE_SHARED(hull, "models/jvrc1/convex/jvrc1/WAIST_Y_S-ch.txt");
  std::vector<Eigen::Vector3d> box;
  for (int i = 0; i < 8; ++i)
    box.emplace_back(i & 1 ? 0.1 : -0.1, i & 2 ? 0.03 : -0.03, i & 4 ? 0.07 : -0.07);
  for (const auto& points : {cg::readPolyhedronPoints(hull), box}) {
    const cg::StpBv built = cg::buildStpBv(points, {0.005, 1.0, true});
    const std::string dir = ct::makeTempDir("schio");
    cg::writeStpBvText(built, dir + "/a.txt");
    const cg::StpBv read = cg::readStpBvText(dir + "/a.txt");
    cg::writeStpBvText(read, dir + "/b.txt");
    EXPECT_EQ(ct::slurp(dir + "/a.txt"), ct::slurp(dir + "/b.txt"));
    const auto& x = built.description();
    const auto& y = read.description();
    ASSERT_EQ(x.small_spheres.size(), y.small_spheres.size());
    ASSERT_EQ(x.big_spheres.size(), y.big_spheres.size());
    ASSERT_EQ(x.tori.size(), y.tori.size());
    for (std::size_t i = 0; i < x.small_spheres.size(); ++i) {
      EXPECT_TRUE(sameBits(x.small_spheres[i].center, y.small_spheres[i].center));
      ASSERT_EQ(x.small_spheres[i].cones.size(), y.small_spheres[i].cones.size());
      for (std::size_t k = 0; k < x.small_spheres[i].cones.size(); ++k) {
        EXPECT_TRUE(sameBits(x.small_spheres[i].cones[k].axis, y.small_spheres[i].cones[k].axis));
        EXPECT_TRUE(
            sameBits(x.small_spheres[i].cones[k].cos_angle, y.small_spheres[i].cones[k].cos_angle));
      }
    }
    for (std::size_t i = 0; i < x.big_spheres.size(); ++i) {
      EXPECT_TRUE(sameBits(x.big_spheres[i].center, y.big_spheres[i].center));
      for (std::size_t k = 0; k < 3; ++k)
        EXPECT_TRUE(sameBits(x.big_spheres[i].planes[k].normal, y.big_spheres[i].planes[k].normal));
    }
    for (std::size_t i = 0; i < x.tori.size(); ++i) {
      EXPECT_EQ(x.tori[i].real, y.tori[i].real);
      EXPECT_TRUE(sameBits(x.tori[i].circle_radius, y.tori[i].circle_radius));
      EXPECT_TRUE(sameBits(x.tori[i].center, y.tori[i].center));
    }
    // Merged faces survive the round trip (their triangles share the centre).
    EXPECT_EQ(built.mergedBigSphereCount(), read.mergedBigSphereCount());
    cg::SupportHint h1, h2;
    for (const auto& v : ct::fibonacciDirections(2000))
      EXPECT_EQ(built.support(v, h1), read.support(v, h2));
    std::filesystem::remove_all(dir);
  }
}

TEST(SchIo, PolyhedronFilesGiveTheirHullVertices) {
  CLEARANCE_REQUIRE_SHARED(otp, "data/sch/sample_polyhedron.otp");
  CLEARANCE_REQUIRE_SHARED(ch, "models/jvrc1/convex/jvrc1/NECK_P_S-ch.txt");
  for (const std::string& path : {otp, ch}) {
    SCOPED_TRACE(path);
    const auto vertices = cg::readPolyhedronPoints(path);
    // Every point of the file (read as an 'x y z' block) is inside the returned vertices' hull:
    // same support in every direction.
    std::ifstream in(path);
    int dim = 0, n = 0, facets = 0, ridges = 0;
    in >> dim >> n >> facets >> ridges;
    std::vector<Eigen::Vector3d> all(static_cast<std::size_t>(n));
    for (auto& p : all)
      in >> p.x() >> p.y() >> p.z();
    EXPECT_LE(vertices.size(), all.size());
    for (const auto& v : ct::fibonacciDirections(2000))
      EXPECT_NEAR(ct::pointSupport(vertices, v), ct::pointSupport(all, v), 1e-12);
  }
  // NECK_P_S: 1716 points, 398 triangles, so 398 / 2 + 2 = 201 hull vertices.
  EXPECT_EQ(cg::readPolyhedronPoints(ch).size(), 201u);
  const auto otp_vertices = cg::readPolyhedronPoints(otp);
  EXPECT_EQ(otp_vertices.size(),
            96u);  // README: 96 points, all on the hull (188 = 2·96 - 4 triangles)
}

TEST(SchIo, ErrorsNameTheFileTheLineAndWhatWasExpected) {
  const std::string dir = ct::makeTempDir("schio-bad");
  const std::string path = dir + "/bad.txt";
  {
    std::ofstream out(path);
    out << "0.005 1\n2\n0.005 0 0 0\n0\n0.005 1 0 zero\n";
  }
  try {
    cg::readStpBvText(path);
    FAIL() << "no error";
  } catch (const cg::GeometryError& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find(path + ":5:"), std::string::npos) << message;
    EXPECT_NE(message.find("small sphere 1 centre z"), std::string::npos) << message;
    EXPECT_NE(message.find("'zero'"), std::string::npos) << message;
  }
  {
    std::ofstream out(path);
    out << "0.005 1\n1\n0.005 0 0 0\n1\n7 0.1 1 0 0\n0\n0\n";  // neighbour 7 does not exist
  }
  EXPECT_THROW(cg::readStpBvText(path), cg::GeometryError);
  {
    std::ofstream out(path);
    out << "3\n2 1 0\n0 0 0\n1 1 1\n3 0 1 5\n";  // facet vertex out of range
  }
  try {
    cg::readPolyhedronPoints(path);
    FAIL() << "no error";
  } catch (const cg::GeometryError& e) {
    EXPECT_NE(std::string(e.what()).find(path + ":5:"), std::string::npos) << e.what();
  }
  EXPECT_THROW(cg::readPolyhedronPoints(dir + "/missing.otp"), cg::GeometryError);
  {
    std::ofstream out(path);
    out << "# points\n0 0 0\n1 2\n";
  }
  EXPECT_THROW(cg::readPointsText(path), cg::GeometryError);
  std::filesystem::remove_all(dir);
}
