// URDF loading: joint order, joint kinds the real models lack (continuous, prismatic, prismatic
// mimic, floating), primitives, package resolution, and every bad input the issue names.

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <filesystem>
#include <fstream>

#include "clearance/model/error.hpp"
#include "clearance/model/kinematics.hpp"
#include "clearance/model/urdf_loader.hpp"
#include "kdl_oracle.hpp"
#include "robots.hpp"

namespace clearance {
namespace {

namespace fs = std::filesystem;
using model::JointType;
using model::ModelError;

/// A link with an inertial, optionally a box collision.
std::string link(const std::string& name, bool box = false) {
  std::string s = "<link name='" + name +
                  "'><inertial><mass value='1'/><origin xyz='0.01 0.02 0.03'/>"
                  "<inertia ixx='0.01' iyy='0.01' izz='0.01' ixy='0' ixz='0' iyz='0'/></inertial>";
  if (box)
    s += "<collision><origin xyz='0 0 0.1' rpy='0 0 0.3'/><geometry><box size='0.1 0.2 "
         "0.3'/></geometry></collision>";
  return s + "</link>";
}

std::string joint(const std::string& name, const std::string& type, const std::string& parent,
                  const std::string& child, const std::string& extra = "") {
  return "<joint name='" + name + "' type='" + type + "'><parent link='" + parent +
         "'/><child link='" + child +
         "'/><origin xyz='0.1 0.2 0.3' rpy='0.1 -0.2 0.3'/><axis xyz='0.2 0.3 0.9'/>" + extra +
         "</joint>";
}

const std::string kLimit = "<limit lower='-1' upper='1.5' velocity='2' effort='10'/>";

/// A tree exercising every joint kind, with children listed out of alphabetical order.
std::string mixedRobot() {
  return "<robot name='mixed'>" + link("base") + link("z_arm", true) + link("a_arm", true) +
         link("slider", true) + link("follower") + link("wheel") + link("flyer", true) +
         joint("z_joint", "revolute", "base", "z_arm", kLimit) +
         joint("a_joint", "prismatic", "base", "a_arm", kLimit) +
         joint("slide", "prismatic", "z_arm", "slider", kLimit) +
         joint("follow", "prismatic", "slider", "follower",
               kLimit + "<mimic joint='slide' multiplier='-0.5' offset='0.1'/>") +
         joint("wheel_joint", "continuous", "a_arm", "wheel", "<limit velocity='3' effort='1'/>") +
         joint("flyer_joint", "floating", "wheel", "flyer") + "</robot>";
}

model::RobotDescription load(const std::string& xml, bool floating = false) {
  model::LoadOptions options;
  options.floating_base = floating;
  return model::loadUrdfString(xml, "test.urdf", fs::temp_directory_path().string(), options);
}

TEST(UrdfLoader, JointsAreDepthFirstInDocumentOrder) {
  const auto desc = load(mixedRobot());
  const auto& m = desc.model;
  std::vector<std::string> names;
  for (const auto& j : m.joints)
    names.push_back(j.name);
  // z_joint is listed before a_joint in the file, so its subtree comes first (not alphabetical).
  EXPECT_EQ(names, (std::vector<std::string>{"root", "z_joint", "slide", "follow", "a_joint",
                                             "wheel_joint", "flyer_joint"}));
  EXPECT_EQ(m.nq, 1 + 1 + 1 + 1 + 7);  // follow is a mimic: no slot
  EXPECT_EQ(m.nv, 1 + 1 + 1 + 1 + 6);
  const auto& follow = m.joints[m.jointIndex("follow")];
  ASSERT_TRUE(follow.mimic.has_value());
  EXPECT_EQ(follow.q_index, -1);
  EXPECT_EQ(m.joints[follow.mimic->leader].name, "slide");
  EXPECT_DOUBLE_EQ(follow.mimic->multiplier, -0.5);
  EXPECT_EQ(m.joints[m.jointIndex("wheel_joint")].type, JointType::Continuous);
  EXPECT_FALSE(std::isfinite(m.joints[m.jointIndex("wheel_joint")].upper));
  EXPECT_EQ(m.joints[m.jointIndex("flyer_joint")].type, JointType::Floating);
  EXPECT_DOUBLE_EQ(m.total_mass, 7.0);
}

TEST(UrdfLoader, SmallRobotMatchesKdlAndFiniteDifferences) {
  // KDL treats a floating joint as fixed, so compare the tree without the flyer against KDL and
  // the whole tree (with a free-flyer base too) against finite differences.
  std::string xml = mixedRobot();
  const auto pos = xml.find("<joint name='flyer_joint'");
  const std::string no_flyer = xml.substr(0, pos) + "</robot>";
  std::string without_flyer_link = no_flyer;
  without_flyer_link.replace(without_flyer_link.find(link("flyer", true)),
                             link("flyer", true).size(), "");
  const auto desc = load(without_flyer_link);
  const testing::KdlOracle kdl(without_flyer_link, desc.model);
  model::Data data(desc.model);
  Eigen::MatrixXd J(6, desc.model.nv);
  for (int k = 0; k < 100; ++k) {
    const Eigen::VectorXd q = model::randomConfiguration(desc.model, 50 + k);
    model::forwardKinematics(desc.model, data, q);
    const auto qk = kdl.toKdl(data);
    for (int l = 0; l < desc.model.nlinks(); ++l) {
      Eigen::Matrix3d R;
      Eigen::Vector3d p;
      kdl.pose(qk, desc.model.links[l].name, R, p);
      EXPECT_LT((p - data.link_position[l]).norm(), 1e-9);
      EXPECT_LT((R - data.link_rotation[l]).norm(), 1e-9);
      model::linkJacobian(desc.model, data, l, J);
      EXPECT_LT((kdl.jacobian(qk, desc.model.links[l].name) - J).cwiseAbs().maxCoeff(), 1e-9);
    }
  }

  const auto full = load(xml, /*floating=*/true);
  const auto& m = full.model;
  model::Data d(m), plus(m), minus(m);
  Eigen::MatrixXd Jf(6, m.nv);
  Eigen::VectorXd qp(m.nq), qm(m.nq), dv(m.nv);
  constexpr double h = 1e-6;
  for (int k = 0; k < 20; ++k) {
    const Eigen::VectorXd q = model::randomConfiguration(m, 70 + k);
    model::forwardKinematics(m, d, q);
    for (int c = 0; c < m.nv; ++c) {
      dv.setZero();
      dv[c] = 1;
      model::integrate(m, q, dv, h, qp);
      model::integrate(m, q, dv, -h, qm);
      model::forwardKinematics(m, plus, qp);
      model::forwardKinematics(m, minus, qm);
      for (int l = 0; l < m.nlinks(); ++l) {
        model::linkJacobian(m, d, l, Jf);
        const Eigen::Vector3d lin = (plus.link_position[l] - minus.link_position[l]) / (2 * h);
        const Eigen::AngleAxisd aa(plus.link_rotation[l] * minus.link_rotation[l].transpose());
        const Eigen::Vector3d ang = aa.angle() * aa.axis() / (2 * h);
        EXPECT_LT((lin - Jf.col(c).head<3>()).norm(), 1e-7) << m.links[l].name << " col " << c;
        EXPECT_LT((ang - Jf.col(c).tail<3>()).norm(), 1e-7) << m.links[l].name << " col " << c;
      }
    }
  }
}

TEST(UrdfLoader, MimicFollowsItsLeader) {
  const auto desc = load(mixedRobot());
  const auto& m = desc.model;
  model::Data data(m);
  Eigen::VectorXd q = m.neutralConfiguration();
  q[m.joints[m.jointIndex("slide")].q_index] = 0.4;
  model::forwardKinematics(m, data, q);
  EXPECT_DOUBLE_EQ(data.joint_position[m.jointIndex("follow")], -0.5 * 0.4 + 0.1);
}

TEST(UrdfLoader, PrimitivesArePlacedByTheirOrigin) {
  const auto desc = load(mixedRobot());
  ASSERT_EQ(desc.bodies.size(), 4u);
  const auto& b = desc.bodies.front();
  EXPECT_EQ(b.link, "z_arm");
  ASSERT_EQ(b.points.size(), 8u);
  const Eigen::Matrix3d R = Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  for (const auto& p : b.points) {
    const Eigen::Vector3d local = R.transpose() * (p - Eigen::Vector3d(0, 0, 0.1));
    EXPECT_NEAR(std::abs(local.x()), 0.05, 1e-12);
    EXPECT_NEAR(std::abs(local.y()), 0.1, 1e-12);
    EXPECT_NEAR(std::abs(local.z()), 0.15, 1e-12);
  }
}

TEST(UrdfLoader, CylindersAndSpheresAreBoundedByTheirPoints) {
  const std::string xml =
      "<robot name='r'><link name='a'><collision><geometry><cylinder radius='0.1' "
      "length='0.4'/></geometry></collision>"
      "<collision><origin xyz='0 0 1'/><geometry><sphere "
      "radius='0.2'/></geometry></collision></link></robot>";
  const auto desc = load(xml);
  ASSERT_EQ(desc.bodies.size(), 1u);
  // Every point lies outside (or on) the primitive it stands for, and the support in the
  // primitive's extreme directions reaches it: the hull contains the primitive.
  double max_cyl_xy = 0, max_sphere = 0;
  for (const auto& p : desc.bodies[0].points) {
    if (std::abs(p.z()) <= 0.2 + 1e-12) {
      EXPECT_GE(p.head<2>().norm(), 0.1 - 1e-12);
      max_cyl_xy = std::max(max_cyl_xy, p.x());
    } else {
      EXPECT_GE((p - Eigen::Vector3d(0, 0, 1)).norm(), 0.2 - 1e-12);
      max_sphere = std::max(max_sphere, p.z() - 1.0);
    }
  }
  EXPECT_GE(max_cyl_xy, 0.1);
  EXPECT_GE(max_sphere, 0.2);
}

TEST(UrdfLoader, FloatingBaseConfigurationLayout) {
  const auto desc = load(mixedRobot(), true);
  const auto& m = desc.model;
  EXPECT_TRUE(m.floating_base);
  EXPECT_EQ(m.joints[0].name, "root_joint");
  EXPECT_EQ(m.joints[0].q_index, 0);
  EXPECT_EQ(m.joints[1].q_index, 7);
  EXPECT_EQ(m.joints[1].v_index, 6);
  const Eigen::VectorXd q = m.neutralConfiguration();
  EXPECT_DOUBLE_EQ(q[6], 1.0);  // qw
}

TEST(UrdfLoader, VelocitySlotsAreNamedByTheirJoint) {
  // Fixed base: one slot per moving joint, none for the mimic, six for the floating flyer.
  const auto fixed = load(mixedRobot()).model;
  EXPECT_EQ(fixed.velocityNames(),
            (std::vector<std::string>{"z_joint", "slide", "a_joint", "wheel_joint", "flyer_joint x",
                                      "flyer_joint y", "flyer_joint z", "flyer_joint rx",
                                      "flyer_joint ry", "flyer_joint rz"}));
  // Floating base: the base's six slots first.
  const auto floating = load(mixedRobot(), true).model;
  const auto names = floating.velocityNames();
  ASSERT_EQ(static_cast<int>(names.size()), floating.nv);
  EXPECT_EQ(names[0], "base x");
  EXPECT_EQ(names[5], "base rz");
  EXPECT_EQ(names[6], "z_joint");
}

TEST(UrdfLoader, IntegrationMovesTheBaseOnSe3) {
  const auto desc = load(mixedRobot(), true);
  const auto& m = desc.model;
  Eigen::VectorXd q = m.neutralConfiguration(), v = Eigen::VectorXd::Zero(m.nv), out(m.nq);
  // A quarter turn about z while moving along the base x axis traces a quarter circle.
  v[0] = M_PI / 2;
  v[5] = M_PI / 2;
  model::integrate(m, q, v, 1.0, out);
  EXPECT_NEAR(out[0], 1.0, 1e-12);
  EXPECT_NEAR(out[1], 1.0, 1e-12);
  EXPECT_NEAR(out[5], std::sin(M_PI / 4), 1e-12);
  EXPECT_NEAR(out[6], std::cos(M_PI / 4), 1e-12);
}

TEST(UrdfLoader, PackageUrisResolve) {
  CLEARANCE_REQUIRE_SHARED(pkg, "models/jvrc1");
  model::LoadOptions options;
  options.package_paths.add("jvrc_description", pkg);
  const auto desc = model::loadUrdf(pkg + "/urdf/jvrc1.urdf", options);
  EXPECT_GE(desc.bodies.size(), 30u);
  // The same through ROS_PACKAGE_PATH (the package's parent folder; its package.xml names it).
  model::LoadOptions ros;
  ros.load_geometry = true;
  setenv("ROS_PACKAGE_PATH", pkg.c_str(), 1);
  EXPECT_NO_THROW(model::loadUrdf(pkg + "/urdf/jvrc1.urdf", ros));
  unsetenv("ROS_PACKAGE_PATH");
}

TEST(UrdfLoader, TalosWarnsAboutWhatItIgnores) {
  auto robot = testing::sharedRobot("talos");
  if (!robot) GTEST_SKIP() << "shared models absent";
  model::LoadOptions options;
  options.package_paths.add(robot->package_name, robot->package_dir);
  const auto desc = model::loadUrdf(robot->urdf, options);
  EXPECT_FALSE(desc.warnings.empty());
  bool mimic = false;
  for (const auto& w : desc.warnings)
    mimic = mimic || w.find("mimic") != std::string::npos;
  EXPECT_TRUE(mimic);
}

TEST(UrdfLoader, JvrcHasTenMimicJoints) {
  auto robot = testing::sharedRobot("jvrc1");
  if (!robot) GTEST_SKIP() << "shared models absent";
  model::LoadOptions options;
  options.package_paths.add(robot->package_name, robot->package_dir);
  options.load_geometry = false;
  const auto desc = model::loadUrdf(robot->urdf, options);
  int mimics = 0;
  for (const auto& j : desc.model.joints)
    mimics += j.mimic ? 1 : 0;
  EXPECT_EQ(mimics, 10);
}

// ---- bad input: one clear message naming the file, element and value ----

void expectError(const std::function<void()>& f, const std::vector<std::string>& fragments) {
  try {
    f();
    ADD_FAILURE() << "expected a ModelError";
  } catch (const ModelError& e) {
    for (const auto& frag : fragments)
      EXPECT_NE(std::string(e.what()).find(frag), std::string::npos)
          << "'" << e.what() << "' lacks '" << frag << "'";
  }
}

TEST(UrdfLoaderErrors, MissingFile) {
  expectError([] { model::loadUrdf("/nonexistent/robot.urdf", {}); },
              {"/nonexistent/robot.urdf", "no such file"});
}

TEST(UrdfLoaderErrors, MalformedXml) {
  expectError([] { load("<robot name='r'><link name='a'></robot>"); },
              {"test.urdf", "malformed XML", "line"});
}

TEST(UrdfLoaderErrors, UrdfdomErrorsGetTheFileName) {
  // A joint naming a link that does not exist: urdfdom's own message, with our file name.
  expectError(
      [] {
        load("<robot name='r'>" + link("a") + joint("j", "revolute", "a", "ghost", kLimit) +
             "</robot>");
      },
      {"test.urdf", "ghost"});
}

TEST(UrdfLoaderErrors, TwoParentsIsAKinematicLoop) {
  const std::string xml = "<robot name='r'>" + link("a") + link("b") + link("c") +
                          joint("j1", "revolute", "a", "b", kLimit) +
                          joint("j2", "revolute", "b", "c", kLimit) +
                          joint("j3", "revolute", "a", "c", kLimit) + "</robot>";
  expectError([&] { load(xml); }, {"test.urdf", "'c'", "j2", "j3", "two parent"});
}

TEST(UrdfLoaderErrors, UnknownPackage) {
  const std::string xml =
      "<robot name='r'><link name='a'><collision><geometry><mesh "
      "filename='package://nowhere_pkg/m.stl'/>"
      "</geometry></collision></link></robot>";
  expectError([&] { load(xml); }, {"test.urdf", "link 'a'", "nowhere_pkg", "--package-path"});
}

TEST(UrdfLoaderErrors, MissingMesh) {
  const std::string xml =
      "<robot name='r'><link name='a'><collision><geometry><mesh filename='no_such_mesh.stl'/>"
      "</geometry></collision></link></robot>";
  expectError([&] { load(xml); }, {"test.urdf", "link 'a'", "no_such_mesh.stl"});
}

TEST(UrdfLoaderErrors, UnknownGeometry) {
  const std::string xml =
      "<robot name='r'><link name='a'><collision><geometry><capsule radius='0.1' length='0.2'/>"
      "</geometry></collision></link></robot>";
  expectError([&] { load(xml); },
              {"test.urdf", "link 'a'", "capsule", "expected box, cylinder, sphere or mesh"});
}

TEST(UrdfLoaderErrors, NonPositivePrimitive) {
  const std::string xml =
      "<robot name='r'><link name='a'><collision><geometry><sphere radius='-1'/>"
      "</geometry></collision></link></robot>";
  expectError([&] { load(xml); }, {"test.urdf", "link 'a'", "radius"});
}

TEST(UrdfLoaderErrors, ZeroAxisOnAMovingJoint) {
  const std::string xml =
      "<robot name='r'>" + link("a") + link("b") +
      "<joint name='j' type='revolute'><parent link='a'/><child link='b'/><axis xyz='0 0 0'/>" +
      kLimit + "</joint></robot>";
  expectError([&] { load(xml); }, {"test.urdf", "joint 'j'"});
}

TEST(UrdfLoaderErrors, WrongConfigurations) {
  const auto desc = load(mixedRobot(), true);
  const auto& m = desc.model;
  expectError([&] { model::checkConfiguration(m, Eigen::VectorXd::Zero(3), "--q"); },
              {"--q", "3 values", "nq = 18"});
  Eigen::VectorXd q = m.neutralConfiguration();
  q[8] = std::nan("");
  expectError([&] { model::checkConfiguration(m, q, "--q"); }, {"q[8]", "slide", "nan"});
  q = m.neutralConfiguration();
  q[6] = 0.9;
  expectError([&] { model::checkConfiguration(m, q, "--q"); },
              {"quaternion", "root_joint", "norm"});
  q = m.neutralConfiguration();
  q[6] = 1.0 + 5e-7;  // within 1e-6 of unit norm: accepted
  EXPECT_NO_THROW(model::checkConfiguration(m, q, "--q"));
}

}  // namespace
}  // namespace clearance
