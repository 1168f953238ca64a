// loadMeshVertices: the real robots' collision meshes against their published convex hulls, and
// small meshes written here in every format, unit and up-axis the loader must handle.

#include "clearance/model/mesh_loader.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "clearance/model/error.hpp"
#include "shared_data.hpp"

namespace clearance::model {
namespace {

namespace fs = std::filesystem;
using Points = std::vector<Eigen::Vector3d>;

// ---------------------------------------------------------------------------------------------
// Helpers

// Roughly uniform unit directions (Fibonacci sphere): deterministic, no clustering at the poles.
std::vector<Eigen::Vector3d> sphereDirections(int n) {
  std::vector<Eigen::Vector3d> dirs;
  dirs.reserve(static_cast<size_t>(n));
  const double golden = M_PI * (3.0 - std::sqrt(5.0));
  for (int i = 0; i < n; ++i) {
    const double z = 1.0 - 2.0 * (i + 0.5) / n;
    const double r = std::sqrt(1.0 - z * z);
    const double phi = golden * i;
    dirs.emplace_back(r * std::cos(phi), r * std::sin(phi), z);
  }
  return dirs;
}

double support(const Points& points, const Eigen::Vector3d& d) {
  double best = -std::numeric_limits<double>::infinity();
  for (const auto& p : points)
    best = std::max(best, d.dot(p));
  return best;
}

// The vertices of a qhull hull file ("o" output, OFF-like): `3`, then `npoints nfacets nridges`,
// the points, then `3 i j k` per facet; qhull may append a human-readable report after the
// facets, which is ignored. Only points referenced by a facet are hull vertices (qhull lists the
// interior input points too).
Points readQhullHull(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot open " + path);
  int dim = 0;
  size_t npoints = 0, nfacets = 0, nridges = 0;
  in >> dim >> npoints >> nfacets >> nridges;
  if (!in || dim != 3) throw std::runtime_error(path + ": expected a 3-D qhull OFF header");
  Points points(npoints);
  for (auto& p : points) {
    in >> p.x() >> p.y() >> p.z();
    if (!in) throw std::runtime_error(path + ": truncated point list");
  }
  std::vector<bool> used(npoints, false);
  std::string line;
  std::getline(in, line);  // end of the last point's line
  size_t facets = 0;
  while (facets < nfacets && std::getline(in, line)) {
    std::istringstream ls(line);
    size_t count = 0;
    if (!(ls >> count)) break;  // the report after the facets
    for (size_t k = 0; k < count; ++k) {
      size_t index = 0;
      if (!(ls >> index) || index >= npoints) {
        throw std::runtime_error(path + ": bad facet line '" + line + "'");
      }
      used[index] = true;
    }
    ++facets;
  }
  if (facets != nfacets) throw std::runtime_error(path + ": fewer facets than the header says");
  Points vertices;
  for (size_t i = 0; i < npoints; ++i) {
    if (used[i]) vertices.push_back(points[i]);
  }
  return vertices;
}

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

void writeText(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
  ASSERT_TRUE(out.good()) << path;
}

// Every point of `actual` is one of `expected` and every expected point is present (duplicates
// are allowed either way: the loader does not merge them).
void expectSamePointSet(const Points& actual, const Points& expected, double tol = 1e-6) {
  ASSERT_FALSE(actual.empty());
  auto near = [tol](const Points& set, const Eigen::Vector3d& p) {
    return std::any_of(set.begin(), set.end(),
                       [&](const Eigen::Vector3d& q) { return (p - q).norm() <= tol; });
  };
  for (const auto& p : actual) {
    EXPECT_TRUE(near(expected, p)) << "unexpected point " << p.transpose();
  }
  for (const auto& p : expected) {
    EXPECT_TRUE(near(actual, p)) << "missing point " << p.transpose();
  }
}

std::string asciiStl(const std::vector<std::array<Eigen::Vector3d, 3>>& triangles) {
  std::ostringstream s;
  s.precision(17);
  s << "solid test\n";
  for (const auto& t : triangles) {
    const Eigen::Vector3d n = (t[1] - t[0]).cross(t[2] - t[0]).normalized();
    s << "  facet normal " << n.x() << ' ' << n.y() << ' ' << n.z() << "\n    outer loop\n";
    for (const auto& v : t)
      s << "      vertex " << v.x() << ' ' << v.y() << ' ' << v.z() << '\n';
    s << "    endloop\n  endfacet\n";
  }
  s << "endsolid test\n";
  return s.str();
}

void writeBinaryStl(const std::string& path,
                    const std::vector<std::array<Eigen::Vector3d, 3>>& triangles) {
  std::ofstream out(path, std::ios::binary);
  // The header must not start with "solid", or readers may take the file for ASCII.
  char header[80] = {};
  std::strncpy(header, "binary STL written by clearance_mesh_loader_test", sizeof(header) - 1);
  out.write(header, sizeof(header));
  const auto count = static_cast<std::uint32_t>(triangles.size());
  out.write(reinterpret_cast<const char*>(&count), sizeof(count));
  for (const auto& t : triangles) {
    const Eigen::Vector3f n = (t[1] - t[0]).cross(t[2] - t[0]).normalized().cast<float>();
    out.write(reinterpret_cast<const char*>(n.data()), 3 * sizeof(float));
    for (const auto& v : t) {
      const Eigen::Vector3f vf = v.cast<float>();
      out.write(reinterpret_cast<const char*>(vf.data()), 3 * sizeof(float));
    }
    const std::uint16_t attributes = 0;
    out.write(reinterpret_cast<const char*>(&attributes), sizeof(attributes));
  }
  ASSERT_TRUE(out.good()) << path;
}

// A COLLADA file with one triangle-list geometry instanced by `parent` > `child` nodes whose
// <matrix> transforms (row-major, in file units) are given.
std::string collada(const std::string& unit_meter, const std::string& up_axis, const Points& tri,
                    const Eigen::Matrix4d& parent, const Eigen::Matrix4d& child) {
  std::ostringstream s;
  s.precision(17);
  auto matrix = [&s](const Eigen::Matrix4d& m) {
    s << "<matrix sid=\"transform\">";
    for (int r = 0; r < 4; ++r) {
      for (int c = 0; c < 4; ++c)
        s << m(r, c) << ' ';
    }
    s << "</matrix>";
  };
  s << R"(<?xml version="1.0" encoding="utf-8"?>
<COLLADA xmlns="http://www.collada.org/2005/11/COLLADASchema" version="1.4.1">
  <asset><unit name="u" meter=")"
    << unit_meter << R"("/><up_axis>)" << up_axis << R"(</up_axis></asset>
  <library_geometries><geometry id="g" name="g"><mesh>
    <source id="g-pos"><float_array id="g-pos-array" count=")"
    << 3 * tri.size() << "\">";
  for (const auto& p : tri)
    s << p.x() << ' ' << p.y() << ' ' << p.z() << ' ';
  s << R"(</float_array>
      <technique_common><accessor source="#g-pos-array" count=")"
    << tri.size() << R"(" stride="3">
        <param name="X" type="float"/><param name="Y" type="float"/><param name="Z" type="float"/>
      </accessor></technique_common></source>
    <vertices id="g-vtx"><input semantic="POSITION" source="#g-pos"/></vertices>
    <triangles count=")"
    << tri.size() / 3 << R"("><input semantic="VERTEX" source="#g-vtx" offset="0"/><p>)";
  for (size_t i = 0; i < tri.size(); ++i)
    s << i << ' ';
  s << R"(</p></triangles>
  </mesh></geometry></library_geometries>
  <library_visual_scenes><visual_scene id="Scene" name="Scene">
    <node id="parent" name="parent" type="NODE">)";
  matrix(parent);
  s << R"(
      <node id="child" name="child" type="NODE">)";
  matrix(child);
  s << R"(<instance_geometry url="#g"/></node>
    </node>
  </visual_scene></library_visual_scenes>
  <scene><instance_visual_scene url="#Scene"/></scene>
</COLLADA>
)";
  return s.str();
}

Eigen::Matrix4d pose(const Eigen::AngleAxisd& rotation, const Eigen::Vector3d& translation) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = rotation.toRotationMatrix();
  t.translation() = translation;
  return t.matrix();
}

Points transformed(const Points& points, const Eigen::Matrix4d& m, double scale) {
  Points out;
  for (const auto& p : points)
    out.push_back(scale * (m * p.homogeneous()).head<3>());
  return out;
}

class MeshLoaderFiles : public ::testing::Test {
 protected:
  void SetUp() override { dir_ = clearance::testing::makeTempDir("mesh-loader"); }
  void TearDown() override {
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }
  std::string file(const std::string& name) const { return (fs::path(dir_) / name).string(); }

  // Two triangles sharing an edge, not in any coordinate plane, so a swapped axis shows.
  const std::vector<std::array<Eigen::Vector3d, 3>> triangles_{
      {{{0.1, 0.2, 0.3}, {0.5, -0.25, 0.125}, {-0.3, 0.7, 0.9}}},
      {{{0.5, -0.25, 0.125}, {-0.3, 0.7, 0.9}, {1.5, 2.5, -3.5}}}};
  Points allVertices() const {
    Points out;
    for (const auto& t : triangles_)
      out.insert(out.end(), t.begin(), t.end());
    return out;
  }

  std::string dir_;
};

// Expects loadMeshVertices(path) to throw a ModelError whose message names the file.
void expectModelErrorNaming(const std::string& path) {
  try {
    (void)loadMeshVertices(path);
    ADD_FAILURE() << "no ModelError for " << path;
  } catch (const ModelError& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
  }
}

// ---------------------------------------------------------------------------------------------
// Real robots

// The hull files are in each mesh file's own frame after its node transforms (mc_rtc builds them
// from the same DAE files), so equal supports mean the node transforms are applied and the
// Z_UP files are not rotated. Some JVRC-1 files carry a 0.01 node scale or a rotated second node.
TEST(MeshLoaderShared, JvrcBodiesMatchTheirConvexHulls) {
  CLEARANCE_REQUIRE_SHARED(meshes, "models/jvrc1/meshes");
  CLEARANCE_REQUIRE_SHARED(hulls, "models/jvrc1/convex/jvrc1");
  const auto dirs = sphereDirections(1000);
  int bodies = 0;
  for (const auto& entry : fs::directory_iterator(meshes)) {
    if (lower(entry.path().extension().string()) != ".dae") continue;
    const std::string body = entry.path().stem().string();
    SCOPED_TRACE(body);
    const fs::path hull_file = fs::path(hulls) / (body + "-ch.txt");
    ASSERT_TRUE(fs::exists(hull_file)) << hull_file;
    const Points loaded = loadMeshVertices(entry.path().string());
    const Points hull = readQhullHull(hull_file.string());
    ASSERT_GE(hull.size(), 4u);
    double worst = 0.0;
    for (const auto& d : dirs)
      worst = std::max(worst, std::abs(support(loaded, d) - support(hull, d)));
    EXPECT_LE(worst, 1e-4) << "largest support difference " << worst << " m";
    ++bodies;
  }
  EXPECT_EQ(bodies, 35);
}

void expectAllStlLoad(const std::string& root, size_t expected_files) {
  size_t files = 0;
  for (const auto& entry : fs::recursive_directory_iterator(root)) {
    if (!entry.is_regular_file() || lower(entry.path().extension().string()) != ".stl") continue;
    SCOPED_TRACE(entry.path().string());
    const Points points = loadMeshVertices(entry.path().string());
    EXPECT_GE(points.size(), 3u);
    for (const auto& p : points) {
      ASSERT_TRUE(p.allFinite());
      // Robot parts: a few metres at most, whatever the file's unit (catches mm read as m).
      ASSERT_LT(p.norm(), 2.0) << p.transpose();
    }
    ++files;
  }
  EXPECT_EQ(files, expected_files);
}

// TALOS mixes binary `.STL` and `.stl` files.
TEST(MeshLoaderShared, TalosMeshesLoad) {
  CLEARANCE_REQUIRE_SHARED(root, "models/talos");
  expectAllStlLoad(root, 24);
}

TEST(MeshLoaderShared, PandaMeshesLoad) {
  CLEARANCE_REQUIRE_SHARED(root, "models/panda");
  expectAllStlLoad(root, 9);
}

// ---------------------------------------------------------------------------------------------
// Files written here

TEST_F(MeshLoaderFiles, AsciiStl) {
  writeText(file("part.stl"), asciiStl(triangles_));
  expectSamePointSet(loadMeshVertices(file("part.stl")), allVertices());
}

TEST_F(MeshLoaderFiles, BinaryStl) {
  writeBinaryStl(file("part.stl"), triangles_);
  expectSamePointSet(loadMeshVertices(file("part.stl")), allVertices());
}

TEST_F(MeshLoaderFiles, Obj) {
  std::ostringstream s;
  s.precision(17);
  s << "# written by clearance_mesh_loader_test\no part\n";
  for (const auto& p : allVertices())
    s << "v " << p.x() << ' ' << p.y() << ' ' << p.z() << '\n';
  s << "f 1 2 3\nf 4 5 6\n";
  writeText(file("part.obj"), s.str());
  expectSamePointSet(loadMeshVertices(file("part.obj")), allVertices());
}

TEST_F(MeshLoaderFiles, UpperAndMixedCaseExtensions) {
  writeBinaryStl(file("part.STL"), triangles_);
  expectSamePointSet(loadMeshVertices(file("part.STL")), allVertices());
  writeText(file("part.Stl"), asciiStl(triangles_));
  expectSamePointSet(loadMeshVertices(file("part.Stl")), allVertices());
  writeText(file("part.OBJ"), "v 1 2 3\nv 4 5 6\nv 7 8 -9\nf 1 2 3\n");
  expectSamePointSet(loadMeshVertices(file("part.OBJ")), {{1, 2, 3}, {4, 5, 6}, {7, 8, -9}});
  const Points tri{{1, 2, 3}, {4, 5, 6}, {7, 8, -9}};
  const Eigen::Matrix4d id = Eigen::Matrix4d::Identity();
  writeText(file("part.Dae"), collada("1", "Z_UP", tri, id, id));
  expectSamePointSet(loadMeshVertices(file("part.Dae")), tri);
  writeText(file("part.DAE"), collada("1", "Z_UP", tri, id, id));
  expectSamePointSet(loadMeshVertices(file("part.DAE")), tri);
}

// Centimetres, Z_UP, nested node transforms: points = 0.01 * parent * child * p. The node
// translations are in file units too, so they are scaled as well. Z_UP must not be turned into
// assimp's Y_UP (that would map (x, y, z) to (x, z, -y)).
TEST_F(MeshLoaderFiles, ColladaUnitAndNodeTransformsZUp) {
  const Points tri{{10, 20, 30}, {-5, 40, 2}, {7, -8, 60}};
  const Eigen::Matrix4d parent =
      pose(Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()), {4, -6, 12});
  const Eigen::Matrix4d child = pose(Eigen::AngleAxisd(-1.1, Eigen::Vector3d::UnitZ()), {0, 5, 0});
  writeText(file("cm.dae"), collada("0.01", "Z_UP", tri, parent, child));
  expectSamePointSet(loadMeshVertices(file("cm.dae")), transformed(tri, parent * child, 0.01),
                     1e-6);
}

// A Y_UP file is in its own frame too: nothing rotated (assimp's native convention, so this
// checks the loader adds no rotation of its own), and millimetres work like centimetres.
TEST_F(MeshLoaderFiles, ColladaYUpIsNotRotated) {
  const Points tri{{100, 200, 300}, {-50, 400, 20}, {70, -80, 600}};
  const Eigen::Matrix4d parent = pose(Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitX()), {1, 2, 3});
  const Eigen::Matrix4d id = Eigen::Matrix4d::Identity();
  writeText(file("mm.dae"), collada("0.001", "Y_UP", tri, parent, id));
  expectSamePointSet(loadMeshVertices(file("mm.dae")), transformed(tri, parent, 0.001), 1e-6);
}

TEST_F(MeshLoaderFiles, ColladaXUpIsNotRotated) {
  const Points tri{{1, 2, 3}, {-0.5, 0.4, 0.2}, {0.7, -0.8, 0.6}};
  const Eigen::Matrix4d id = Eigen::Matrix4d::Identity();
  writeText(file("x.dae"), collada("1", "X_UP", tri, id, id));
  expectSamePointSet(loadMeshVertices(file("x.dae")), tri);
}

// ---------------------------------------------------------------------------------------------
// Errors

TEST_F(MeshLoaderFiles, MissingFile) {
  expectModelErrorNaming(file("no_such_mesh.stl"));
}

TEST_F(MeshLoaderFiles, DirectoryIsNotAMesh) {
  fs::create_directories(file("folder.stl"));
  expectModelErrorNaming(file("folder.stl"));
}

TEST_F(MeshLoaderFiles, GarbageContent) {
  std::string noise(300, '\0');
  for (size_t i = 0; i < noise.size(); ++i)
    noise[i] = static_cast<char>((i * 7919u + 13u) % 251u);
  writeText(file("noise.stl"), noise);
  expectModelErrorNaming(file("noise.stl"));
  writeText(file("noise.dae"), "this is not XML, let alone COLLADA\n");
  expectModelErrorNaming(file("noise.dae"));
  writeText(file("noise.obj"), "not an obj\n");
  expectModelErrorNaming(file("noise.obj"));
  writeText(file("unknown.xyz123"), "what format is this\n");
  expectModelErrorNaming(file("unknown.xyz123"));
}

TEST_F(MeshLoaderFiles, EmptyMeshes) {
  // assimp accepts these and returns a scene whose meshes have no vertices (or no meshes).
  writeText(file("empty.stl"), "solid empty\nendsolid empty\n");
  expectModelErrorNaming(file("empty.stl"));
  writeText(file("zero.stl"), "");
  expectModelErrorNaming(file("zero.stl"));
  writeText(file("empty.obj"), "# only a comment, no vertex at all\no nothing\n");
  expectModelErrorNaming(file("empty.obj"));
  const std::string dae = R"(<?xml version="1.0" encoding="utf-8"?>
<COLLADA xmlns="http://www.collada.org/2005/11/COLLADASchema" version="1.4.1">
  <asset><unit name="meter" meter="1"/><up_axis>Z_UP</up_axis></asset>
  <library_visual_scenes><visual_scene id="Scene" name="Scene">
    <node id="n" name="n" type="NODE"/>
  </visual_scene></library_visual_scenes>
  <scene><instance_visual_scene url="#Scene"/></scene>
</COLLADA>
)";
  writeText(file("empty.dae"), dae);
  expectModelErrorNaming(file("empty.dae"));
}

}  // namespace
}  // namespace clearance::model
