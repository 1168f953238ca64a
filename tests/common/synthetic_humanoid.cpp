#include "synthetic_humanoid.hpp"

#include <Eigen/Geometry>
#include <array>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <stdexcept>

namespace clearance::testing {
namespace {

constexpr double kPi = 3.14159265358979323846;
using Triangle = std::array<Eigen::Vector3d, 3>;

enum class Shape { Ellipsoid, Capsule, Cylinder };

struct LinkSpec {
  std::string name, parent, joint;
  char axis;               ///< joint axis: x, y or z
  Eigen::Vector3d origin;  ///< joint origin in the parent link (m)
  double lower, upper;     ///< rad
  Shape shape;
  Eigen::Vector3d centre;  ///< of the mesh, in the link frame (m)
  Eigen::Vector3d size;    ///< ellipsoid semi-axes; capsule/cylinder: radius, length, -
  char shape_axis;         ///< capsule/cylinder axis
};

Eigen::Vector3d unit(char axis) {
  return axis == 'x'   ? Eigen::Vector3d::UnitX()
         : axis == 'y' ? Eigen::Vector3d::UnitY()
                       : Eigen::Vector3d::UnitZ();
}

/// Rings of points in the canonical frame (axis z): ring k at height z_k with radius ρ_k, `n`
/// points each starting at `phase`; both ends closed by a fan to a pole (or a cap centre).
std::vector<Triangle> lathe(const std::vector<std::array<double, 2>>& rings, int n, double phase,
                            const Eigen::Vector3d& top, const Eigen::Vector3d& bottom) {
  std::vector<std::vector<Eigen::Vector3d>> points;
  for (const auto& [z, rho] : rings) {
    std::vector<Eigen::Vector3d> ring;
    for (int k = 0; k < n; ++k) {
      const double a = phase + 2.0 * kPi * k / n;
      ring.emplace_back(rho * std::cos(a), rho * std::sin(a), z);
    }
    points.push_back(std::move(ring));
  }
  std::vector<Triangle> out;
  for (int k = 0; k < n; ++k) {
    const int k1 = (k + 1) % n;
    out.push_back({top, points.front()[k], points.front()[k1]});
    out.push_back({bottom, points.back()[k1], points.back()[k]});
    for (std::size_t r = 0; r + 1 < points.size(); ++r) {
      out.push_back({points[r][k], points[r + 1][k], points[r + 1][k1]});
      out.push_back({points[r][k], points[r + 1][k1], points[r][k1]});
    }
  }
  return out;
}

std::vector<Triangle> tessellate(const LinkSpec& s, std::mt19937& engine) {
  std::uniform_real_distribution<double> phase_of(0.0, 2.0 * kPi), tilt_of(-0.05, 0.05);
  std::uniform_int_distribution<int> rings_of(23, 35), segments_of(500, 1250);
  const double phase = phase_of(engine);
  std::vector<std::array<double, 2>> rings;
  std::vector<Triangle> mesh;
  if (s.shape == Shape::Cylinder) {
    const double radius = s.size.x(), half = 0.5 * s.size.y();
    rings = {{half, radius}, {-half, radius}};
    mesh = lathe(rings, segments_of(engine), phase, Eigen::Vector3d(0, 0, half),
                 Eigen::Vector3d(0, 0, -half));  // 4n triangles
  } else {
    const int m = rings_of(engine);  // 4m(m - 1) triangles: 2112-4760
    const bool capsule = s.shape == Shape::Capsule;
    const double half = capsule ? 0.5 * s.size.y() : 0.0;
    for (int i = 1; i < m; ++i) {
      const double t = kPi * i / m;  // m odd or even: no ring sits exactly on the equator's seam
      const double z = std::cos(t) + (capsule ? (t < 0.5 * kPi ? half : -half) / s.size.x() : 0.0);
      rings.push_back({z, std::sin(t)});
    }
    const double top = 1.0 + half / s.size.x();
    mesh = lathe(rings, 2 * m, phase, Eigen::Vector3d(0, 0, top), Eigen::Vector3d(0, 0, -top));
    const Eigen::Vector3d scale =
        capsule ? Eigen::Vector3d::Constant(s.size.x()) : Eigen::Vector3d(s.size);
    for (Triangle& t : mesh)
      for (Eigen::Vector3d& p : t)
        p = p.cwiseProduct(scale);
  }
  // Canonical z onto the shape's axis, a small seeded tilt, then the centre.
  const Eigen::Quaterniond onto =
      Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), unit(s.shape_axis));
  const Eigen::Matrix3d R = (Eigen::AngleAxisd(tilt_of(engine), Eigen::Vector3d::UnitX()) *
                             Eigen::AngleAxisd(tilt_of(engine), Eigen::Vector3d::UnitY()) * onto)
                                .toRotationMatrix();
  for (Triangle& t : mesh)
    for (Eigen::Vector3d& p : t)
      p = s.centre + R * p;
  return mesh;
}

void writeBinaryStl(const std::string& path, const std::vector<Triangle>& mesh) {
  std::ofstream out(path, std::ios::binary);
  if (!out) throw std::runtime_error("synthetic humanoid: cannot write " + path);
  char header[80] = "clearance synthetic humanoid link";
  out.write(header, sizeof header);
  const auto count = static_cast<std::uint32_t>(mesh.size());
  out.write(reinterpret_cast<const char*>(&count), 4);
  for (const Triangle& t : mesh) {
    const Eigen::Vector3d n = (t[1] - t[0]).cross(t[2] - t[0]).normalized();
    float values[12];
    for (int c = 0; c < 3; ++c)
      values[c] = static_cast<float>(n[c]);
    for (int v = 0; v < 3; ++v)
      for (int c = 0; c < 3; ++c)
        values[3 + 3 * v + c] = static_cast<float>(t[static_cast<std::size_t>(v)][c]);
    out.write(reinterpret_cast<const char*>(values), sizeof values);
    const std::uint16_t attribute = 0;
    out.write(reinterpret_cast<const char*>(&attribute), 2);
  }
}

std::vector<LinkSpec> layout() {
  using V = Eigen::Vector3d;
  const double q = 1.5;
  std::vector<LinkSpec> links = {
      {"pelvis", "", "", 'z', V::Zero(), 0, 0, Shape::Ellipsoid, V::Zero(), V(0.10, 0.14, 0.08),
       'z'},
      {"waist", "pelvis", "waist_y", 'z', V(0, 0, 0.10), -q, q, Shape::Cylinder, V(0, 0, 0.02),
       V(0.06, 0.06, 0), 'z'},
      {"chest", "waist", "chest_p", 'y', V(0, 0, 0.06), -0.5, 1.0, Shape::Ellipsoid, V(0, 0, 0.17),
       V(0.11, 0.15, 0.15), 'z'},
      {"head", "chest", "neck_y", 'z', V(0, 0, 0.36), -q, q, Shape::Ellipsoid, V(0, 0, 0.11),
       V(0.08, 0.075, 0.10), 'z'},
  };
  for (const char side : {'l', 'r'}) {
    const double s = side == 'l' ? 1.0 : -1.0;
    const std::string p(1, side);
    const std::vector<LinkSpec> limb = {
        {p + "_hip_y", "pelvis", p + "_hip_y", 'z', V(0, s * 0.09, -0.10), -1.0, 1.0,
         Shape::Cylinder, V(0, 0, -0.01), V(0.045, 0.05, 0), 'z'},
        {p + "_hip_r", p + "_hip_y", p + "_hip_r", 'x', V(0, 0, -0.06), -0.6, 0.6, Shape::Cylinder,
         V::Zero(), V(0.045, 0.07, 0), 'x'},
        {p + "_thigh", p + "_hip_r", p + "_hip_p", 'y', V::Zero(), -2.0, 0.7, Shape::Capsule,
         V(0, 0, -0.19), V(0.06, 0.26, 0), 'z'},
        {p + "_shin", p + "_thigh", p + "_knee", 'y', V(0, 0, -0.38), 0.0, 2.2, Shape::Capsule,
         V(0, 0, -0.18), V(0.05, 0.24, 0), 'z'},
        {p + "_ankle", p + "_shin", p + "_ankle_p", 'y', V(0, 0, -0.36), -1.2, 0.7, Shape::Cylinder,
         V::Zero(), V(0.035, 0.06, 0), 'y'},
        {p + "_foot", p + "_ankle", p + "_ankle_r", 'x', V::Zero(), -0.6, 0.6, Shape::Ellipsoid,
         V(0.03, 0, -0.06), V(0.12, 0.06, 0.03), 'z'},
        {p + "_shoulder", "chest", p + "_shoulder_p", 'y', V(0, s * 0.21, 0.28), -q, q,
         Shape::Cylinder, V(0, s * 0.02, 0), V(0.045, 0.06, 0), 'y'},
        {p + "_shoulder_r", p + "_shoulder", p + "_shoulder_r", 'x', V(0, s * 0.05, 0),
         s > 0 ? -0.2 : -q, s > 0 ? q : 0.2, Shape::Cylinder, V::Zero(), V(0.04, 0.06, 0), 'x'},
        {p + "_upper_arm", p + "_shoulder_r", p + "_shoulder_y", 'z', V(0, 0, -0.03), -q, q,
         Shape::Capsule, V(0, 0, -0.13), V(0.045, 0.18, 0), 'z'},
        {p + "_forearm", p + "_upper_arm", p + "_elbow", 'y', V(0, 0, -0.28), -2.2, 0.0,
         Shape::Capsule, V(0, 0, -0.12), V(0.04, 0.16, 0), 'z'},
        {p + "_wrist_y", p + "_forearm", p + "_wrist_y", 'z', V(0, 0, -0.25), -q, q,
         Shape::Cylinder, V::Zero(), V(0.03, 0.04, 0), 'z'},
        {p + "_wrist_p", p + "_wrist_y", p + "_wrist_p", 'y', V(0, 0, -0.03), -1.0, 1.0,
         Shape::Cylinder, V::Zero(), V(0.03, 0.05, 0), 'y'},
        {p + "_hand", p + "_wrist_p", p + "_wrist_r", 'x', V(0, 0, -0.03), -1.0, 1.0,
         Shape::Ellipsoid, V(0, 0, -0.07), V(0.035, 0.025, 0.07), 'z'},
    };
    links.insert(links.end(), limb.begin(), limb.end());
  }
  return links;
}

std::string xyz(const Eigen::Vector3d& v) {
  std::ostringstream s;
  s << v.x() << ' ' << v.y() << ' ' << v.z();
  return s.str();
}

}  // namespace

SyntheticHumanoid writeSyntheticHumanoid(const std::string& dir, unsigned seed) {
  std::mt19937 engine(seed);
  SyntheticHumanoid robot;
  robot.urdf = dir + "/robot.urdf";
  std::ostringstream urdf;
  urdf << "<?xml version=\"1.0\"?>\n<robot name=\"synthetic_humanoid\">\n";
  const std::string meshes = dir + "/meshes";
  std::filesystem::create_directories(meshes);
  for (const LinkSpec& link : layout()) {
    const auto mesh = tessellate(link, engine);
    writeBinaryStl(meshes + "/" + link.name + ".stl", mesh);
    robot.links.push_back(link.name);
    robot.triangles.push_back(static_cast<int>(mesh.size()));
    urdf << "  <link name=\"" << link.name << "\">\n"
         << "    <inertial><mass value=\"1.0\"/><origin xyz=\"" << xyz(link.centre)
         << "\"/><inertia ixx=\"0.01\" ixy=\"0\" ixz=\"0\" iyy=\"0.01\" iyz=\"0\" "
            "izz=\"0.01\"/></inertial>\n"
         << "    <collision><geometry><mesh filename=\"meshes/" << link.name
         << ".stl\"/></geometry></collision>\n  </link>\n";
    if (link.parent.empty()) continue;
    urdf << "  <joint name=\"" << link.joint << "_joint\" type=\"revolute\">\n"
         << "    <parent link=\"" << link.parent << "\"/><child link=\"" << link.name
         << "\"/>\n    <origin xyz=\"" << xyz(link.origin) << "\"/><axis xyz=\""
         << xyz(unit(link.axis)) << "\"/>\n    <limit lower=\"" << link.lower << "\" upper=\""
         << link.upper << "\" velocity=\"5\" effort=\"100\"/>\n  </joint>\n";
  }
  urdf << "</robot>\n";
  std::ofstream(robot.urdf) << urdf.str();
  return robot;
}

std::string writeSyntheticHumanoidDeployment(const std::string& dir, const SyntheticHumanoid& robot,
                                             const std::string& mode, const std::string& cache,
                                             int samples) {
  const std::string path = dir + "/deployment-" + mode + ".yaml";
  std::ofstream out(path);
  out << "robot:\n  urdf: " << robot.urdf << "\n  floating_base: true\n"
      << "proximity:\n  radii: {r: 0.005, R: 1.0}\n"
      << "  activation_distance: 0.01\n  monitoring_distance: 0.10\n"
      << "  cache: " << cache << "\n  pairs:\n    mode: " << mode << "\n";
  if (mode == "automatic") out << "    samples: " << samples << "\n    seed: 1\n";
  return path;
}

}  // namespace clearance::testing
