// Tessellation and volume, against closed forms: a sphere (one point) and Steiner's formula for a
// box, V(box + ball(e)) = V + S e + pi (a + b + c) e^2 + 4/3 pi e^3, between e = r and
// e = r + largest sagitta.

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>

#include "clearance/geometry/error.hpp"
#include "clearance/geometry/stpbv_builder.hpp"
#include "clearance/geometry/stpbv_mesh.hpp"
#include "shared_data.hpp"

namespace cg = clearance::geometry;

TEST(StpBvMesh, SphereVolumeMatchesTheClosedForm) {
  const double r = 0.01;
  const cg::StpBv sphere = cg::buildStpBv({{0.1, 0.2, 0.3}}, {r, 1.0, true});
  const cg::VolumeEstimate estimate = cg::estimateStpBvVolume(sphere, 4);
  const double exact = 4.0 / 3.0 * M_PI * r * r * r;
  EXPECT_LT(estimate.lower_bound, exact);
  EXPECT_NEAR(estimate.volume, exact, std::max(3.0 * estimate.error_estimate, 1e-6 * exact));
  EXPECT_LT(estimate.error_estimate, 1e-3 * exact);
}

TEST(StpBvMesh, BoxVolumeIsWithinSteinerBounds) {
  const double a = 0.2, b = 0.1, c = 0.05, r = 0.005;
  std::vector<Eigen::Vector3d> corners;
  for (int i = 0; i < 8; ++i)
    corners.emplace_back(i & 1 ? a / 2 : -a / 2, i & 2 ? b / 2 : -b / 2, i & 4 ? c / 2 : -c / 2);
  const cg::StpBv stpbv = cg::buildStpBv(corners, {r, 1.0, true});
  auto steiner = [&](double e) {
    return a * b * c + 2 * (a * b + b * c + c * a) * e + M_PI * (a + b + c) * e * e +
           4.0 / 3.0 * M_PI * e * e * e;
  };
  const cg::VolumeEstimate estimate = cg::estimateStpBvVolume(stpbv, 3);
  EXPECT_GT(estimate.volume, steiner(r));
  EXPECT_LT(estimate.volume, steiner(r + stpbv.largestSagitta()));
  // The faces' chords at s + 1 = 4 (16 per side) leave a sagitta of ~2e-5 m: 1e-3 relative.
  EXPECT_LT(estimate.error_estimate, 1e-3 * estimate.volume);
}

TEST(StpBvMesh, ObjFileHasTheMesh) {
  const cg::StpBv stpbv =
      cg::buildStpBv({{0, 0, 0}, {0.1, 0, 0}, {0, 0.1, 0}, {0, 0, 0.1}}, {0.005, 1.0, true});
  const cg::TriangleMesh mesh = cg::tessellateStpBv(stpbv, 2);
  ASSERT_GT(mesh.triangles.size(), 100u);
  const std::string dir = clearance::testing::makeTempDir("stpbv-mesh");
  const std::string path = dir + "/tetra.obj";
  cg::writeObj(mesh, path);
  std::ifstream in(path);
  std::string line;
  std::size_t v = 0, f = 0;
  while (std::getline(in, line)) {
    if (line.rfind("v ", 0) == 0) ++v;
    if (line.rfind("f ", 0) == 0) ++f;
  }
  EXPECT_EQ(v, mesh.vertices.size());
  EXPECT_EQ(f, mesh.triangles.size());
  std::filesystem::remove_all(dir);
  EXPECT_THROW(cg::tessellateStpBv(stpbv, -1), cg::GeometryError);
}

// The patch integral against the mesh estimate (Richardson over the inscribed meshes at levels
// 3 and 4) on a box, a tetrahedron and random ellipsoid point clouds: the same volume within the
// mesh's stated error, and the box between its Steiner bounds. A single point has no faces:
// nullopt, the mesh estimate's case.
TEST(StpBvVolume, PatchIntegralAgreesWithTheMeshEstimate) {
  std::vector<std::vector<Eigen::Vector3d>> bodies;
  std::vector<Eigen::Vector3d> box;
  for (int i = 0; i < 8; ++i)
    box.emplace_back(i & 1 ? 0.1 : -0.1, i & 2 ? 0.05 : -0.05, i & 4 ? 0.025 : -0.025);
  bodies.push_back(box);
  bodies.push_back({{0, 0, 0}, {0.1, 0, 0}, {0, 0.1, 0}, {0, 0, 0.1}});
  std::srand(7);
  for (int n : {30, 100}) {
    std::vector<Eigen::Vector3d> cloud;
    for (int i = 0; i < n; ++i) {
      const Eigen::Vector3d v = Eigen::Vector3d::Random().normalized();
      cloud.emplace_back(0.06 * v.x() + 0.1, 0.03 * v.y(), 0.09 * v.z() - 0.2);
    }
    bodies.push_back(cloud);
  }
  for (std::size_t b = 0; b < bodies.size(); ++b) {
    SCOPED_TRACE("body " + std::to_string(b));
    const cg::StpBv stpbv = cg::buildStpBv(bodies[b], {0.005, 1.0, true});
    const auto integrated = cg::integrateStpBvVolume(stpbv);
    ASSERT_TRUE(integrated.has_value());
    const cg::VolumeEstimate mesh = cg::estimateStpBvVolume(stpbv, 3);
    EXPECT_NEAR(integrated->volume, mesh.volume, 3.0 * mesh.error_estimate + 1e-9 * mesh.volume);
    EXPECT_GT(integrated->volume, mesh.lower_bound);  // the mesh is inscribed
    EXPECT_LT(integrated->error_estimate, 1e-7 * integrated->volume);
    std::cout << "volume " << integrated->volume << " +- " << integrated->error_estimate
              << " (mesh " << mesh.volume << " +- " << mesh.error_estimate << ")\n";
  }
  const double a = 0.2, bb = 0.1, c = 0.05, r = 0.005;
  const cg::StpBv stpbv = cg::buildStpBv(bodies[0], {r, 1.0, true});
  const double box_volume = cg::integrateStpBvVolume(stpbv)->volume;
  const auto steiner = [&](double e) {
    return a * bb * c + 2 * (a * bb + bb * c + c * a) * e + M_PI * (a + bb + c) * e * e +
           4.0 / 3.0 * M_PI * e * e * e;
  };
  EXPECT_GT(box_volume, steiner(r));
  EXPECT_LT(box_volume, steiner(r + stpbv.largestSagitta()));
  EXPECT_FALSE(cg::integrateStpBvVolume(cg::buildStpBv({{0.1, 0.2, 0.3}}, {r, 1.0, true})));
}
