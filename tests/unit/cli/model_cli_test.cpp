// The command-line contract of `clearance model` and `clearance fk` (issue 2), checked through
// the real binary: the JSON keys and their meaning (against urdfdom and tinyxml2 reading the URDF
// independently), forward kinematics and Jacobians against Orocos KDL, fixed and floating base,
// and the exit code and message of every kind of bad input.

#include <gtest/gtest.h>
#include <tinyxml2.h>
#include <urdf_parser/urdf_parser.h>

#include <Eigen/Geometry>
#include <cmath>
#include <fstream>
#include <functional>
#include <iomanip>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "clearance/model/data.hpp"
#include "clearance/model/urdf_loader.hpp"
#include "kdl_oracle.hpp"
#include "robots.hpp"
#include "shared_data.hpp"

namespace clearance {
namespace {

using nlohmann::json;

constexpr int kConfigurations = 5;
constexpr double kKdlTolerance = 1e-9;

std::string readFile(const std::string& path) {
  return testing::readTextFile(path);
}

void writeFile(const std::string& path, const std::string& text) {
  std::ofstream out(path);
  out << text;
}

std::string shellQuote(const std::string& s) {
  std::string out = "'";
  for (char c : s)
    out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

struct CliResult {
  int exit_code = -1;
  std::string out;  ///< stdout
  std::string err;  ///< stderr
};

/// Runs `clearance ARGS` (ARGS already shell-quoted where needed), stdout and stderr apart.
CliResult runCli(const std::string& args) {
  static const std::string dir = testing::makeTempDir("cli-stderr");
  static int counter = 0;
  const std::string err_file = dir + "/stderr-" + std::to_string(counter++) + ".txt";
  const testing::CommandResult r = testing::runCommand(shellQuote(testing::cliPath()) + " " + args +
                                                       " 2>" + shellQuote(err_file));
  CliResult result;
  result.exit_code = r.exit_code;
  result.out = r.output;
  result.err = readFile(err_file);
  return result;
}

json runJson(const std::string& args) {
  const CliResult r = runCli(args);
  EXPECT_EQ(r.exit_code, 0) << "clearance " << args << "\nstderr: " << r.err;
  if (r.exit_code != 0) return json();
  try {
    return json::parse(r.out);
  } catch (const std::exception& e) {
    ADD_FAILURE() << "clearance " << args << " printed no JSON: " << e.what() << "\n" << r.out;
    return json();
  }
}

/// A small URDF with what the real models lack: continuous and prismatic joints, a prismatic
/// mimic, a box with an offset origin, a sphere, two collision elements on one link.
const char* kSmallUrdf = R"(<?xml version="1.0"?>
<robot name="small">
  <link name="base">
    <collision><origin xyz="0.1 0 0" rpy="0 0 0"/><geometry><box size="0.2 0.4 0.6"/></geometry></collision>
  </link>
  <link name="turntable">
    <collision><geometry><sphere radius="0.05"/></geometry></collision>
  </link>
  <link name="slider"/>
  <link name="follower">
    <collision><origin xyz="0 0 0.1"/><geometry><box size="0.02 0.02 0.02"/></geometry></collision>
    <collision><origin xyz="0 0 -0.1"/><geometry><box size="0.02 0.02 0.02"/></geometry></collision>
  </link>
  <link name="arm"/>
  <link name="tool"/>
  <joint name="z_spin" type="continuous">
    <parent link="base"/><child link="turntable"/>
    <origin xyz="0 0 0.3" rpy="0.1 0.2 0.3"/><axis xyz="0 0 1"/>
  </joint>
  <joint name="lift" type="prismatic">
    <parent link="turntable"/><child link="slider"/>
    <origin xyz="0.05 0 0.1" rpy="0 0.4 0"/><axis xyz="0 1 1"/>
    <limit lower="-0.2" upper="0.5" velocity="0.7" effort="100"/>
  </joint>
  <joint name="lift_mimic" type="prismatic">
    <parent link="slider"/><child link="follower"/>
    <origin xyz="0 0.1 0" rpy="0.3 0 -0.2"/><axis xyz="1 0 0"/>
    <limit lower="-1" upper="1" velocity="0.5" effort="100"/>
    <mimic joint="lift" multiplier="-0.5" offset="0.02"/>
  </joint>
  <joint name="elbow" type="revolute">
    <parent link="turntable"/><child link="arm"/>
    <origin xyz="0 0.2 0" rpy="0 0 0.5"/><axis xyz="1 0 0"/>
    <limit lower="-1.5" upper="2.0" velocity="3" effort="10"/>
  </joint>
  <joint name="tool_mount" type="fixed">
    <parent link="arm"/><child link="tool"/><origin xyz="0.3 0 0"/>
  </joint>
</robot>
)";

std::optional<testing::TestRobot> robotByName(const std::string& name) {
  if (name == "small") {
    static const std::string dir = testing::makeTempDir("cli-small");
    writeFile(dir + "/small.urdf", kSmallUrdf);
    return testing::TestRobot{"small", dir + "/small.urdf", "", ""};
  }
  return testing::testRobot(name);
}

std::string robotOptions(const testing::TestRobot& robot, bool floating) {
  return "--urdf " + shellQuote(robot.urdf) + robot.cliPackageOption() +
         (floating ? " --floating-base" : "");
}

/// The link order of the contract, computed here from tinyxml2 and urdfdom: depth-first from
/// the root, children in the document order of their joints. Also returns the moving joints in
/// that order.
void expectedOrder(const std::string& xml, const urdf::ModelInterface& u,
                   std::vector<std::string>& links, std::vector<std::string>& moving_joints) {
  tinyxml2::XMLDocument doc;
  ASSERT_EQ(doc.Parse(xml.c_str(), xml.size()), tinyxml2::XML_SUCCESS);
  std::map<std::string, std::vector<std::string>> child_joints;  // parent link -> joints
  for (auto* e = doc.FirstChildElement("robot")->FirstChildElement("joint"); e;
       e = e->NextSiblingElement("joint"))
    child_joints[e->FirstChildElement("parent")->Attribute("link")].push_back(e->Attribute("name"));
  std::function<void(const std::string&)> visit = [&](const std::string& link) {
    links.push_back(link);
    for (const auto& jn : child_joints[link]) {
      const urdf::JointConstSharedPtr j = u.getJoint(jn);
      if (j->type != urdf::Joint::FIXED) moving_joints.push_back(jn);
      visit(j->child_link_name);
    }
  };
  visit(u.getRoot()->name);
}

std::string urdfTypeName(int type) {
  switch (type) {
    case urdf::Joint::REVOLUTE:
      return "revolute";
    case urdf::Joint::CONTINUOUS:
      return "continuous";
    case urdf::Joint::PRISMATIC:
      return "prismatic";
    case urdf::Joint::FLOATING:
      return "floating";
    case urdf::Joint::FIXED:
      return "fixed";
    default:
      return "other";
  }
}

void expectBound(const json& value, bool bounded, double expected, const std::string& what) {
  if (!bounded) {
    EXPECT_TRUE(value.is_null()) << what << " should be null, is " << value;
  } else {
    ASSERT_TRUE(value.is_number()) << what << " should be " << expected << ", is " << value;
    EXPECT_DOUBLE_EQ(value.get<double>(), expected) << what;
  }
}

Eigen::Vector3d vec3(const json& j) {
  return Eigen::Vector3d(j.at(0).get<double>(), j.at(1).get<double>(), j.at(2).get<double>());
}

Eigen::Matrix3d skew(const Eigen::Vector3d& w) {
  Eigen::Matrix3d S;
  S << 0.0, -w.z(), w.y(), w.z(), 0.0, -w.x(), -w.y(), w.x(), 0.0;
  return S;
}

class CliOnRobot : public testing::RobotParamTest {
 protected:
  std::optional<testing::TestRobot> lookup(const std::string& name) override {
    return robotByName(name);
  }
};

TEST_P(CliOnRobot, ModelJsonFollowsTheContract) {
  const std::string xml = readFile(robot_->urdf);
  const urdf::ModelInterfaceSharedPtr u = urdf::parseURDF(xml);
  ASSERT_TRUE(u);
  std::vector<std::string> expected_links, expected_joints;
  expectedOrder(xml, *u, expected_links, expected_joints);

  for (const bool floating : {false, true}) {
    SCOPED_TRACE(floating ? "floating base" : "fixed base");
    const json m = runJson("model " + robotOptions(*robot_, floating) + " --json");
    ASSERT_TRUE(m.is_object());
    for (const char* key : {"nq", "nv", "joints", "links", "bodies"})
      ASSERT_TRUE(m.contains(key)) << "missing key " << key;

    // Links: every link of the file, depth-first, children in document order.
    EXPECT_EQ(m["links"].get<std::vector<std::string>>(), expected_links);

    // Joints: every non-fixed joint in that order, no entry for the floating base.
    const json& joints = m["joints"];
    ASSERT_TRUE(joints.is_array());
    std::vector<std::string> names;
    for (const auto& e : joints)
      names.push_back(e.at("name").get<std::string>());
    EXPECT_EQ(names, expected_joints);

    // Slots: consecutive after the free-flyer's 7 / 6, none for mimic joints.
    int next_q = floating ? 7 : 0, next_v = floating ? 6 : 0;
    std::map<std::string, const json*> by_name;
    for (const auto& e : joints)
      by_name[e.at("name").get<std::string>()] = &e;
    for (const auto& e : joints) {
      const std::string name = e.at("name").get<std::string>();
      SCOPED_TRACE("joint " + name);
      const urdf::JointConstSharedPtr uj = u->getJoint(name);
      ASSERT_TRUE(uj);
      EXPECT_EQ(e.at("type").get<std::string>(), urdfTypeName(uj->type));
      for (const char* key : {"q_index", "v_index", "lower", "upper", "velocity_limit"})
        EXPECT_TRUE(e.contains(key)) << "missing key " << key;
      if (uj->mimic) {
        EXPECT_TRUE(e.at("q_index").is_null());
        EXPECT_TRUE(e.at("v_index").is_null());
        ASSERT_TRUE(e.contains("mimic"));
        const json& mim = e.at("mimic");
        for (const char* key : {"joint", "multiplier", "offset"})
          ASSERT_TRUE(mim.contains(key)) << "missing mimic key " << key;
        // The leader is a joint with slots of its own.
        ASSERT_TRUE(by_name.count(mim["joint"].get<std::string>())) << mim;
        EXPECT_FALSE(by_name[mim["joint"].get<std::string>()]->at("q_index").is_null());
        if (!u->getJoint(uj->mimic->joint_name)->mimic) {  // a direct mimic: values as written
          EXPECT_EQ(mim["joint"].get<std::string>(), uj->mimic->joint_name);
          EXPECT_DOUBLE_EQ(mim["multiplier"].get<double>(), uj->mimic->multiplier);
          EXPECT_DOUBLE_EQ(mim["offset"].get<double>(), uj->mimic->offset);
        }
      } else {
        EXPECT_FALSE(e.contains("mimic"));
        ASSERT_TRUE(e.at("q_index").is_number_integer());
        ASSERT_TRUE(e.at("v_index").is_number_integer());
        EXPECT_EQ(e.at("q_index").get<int>(), next_q);
        EXPECT_EQ(e.at("v_index").get<int>(), next_v);
        const bool free = uj->type == urdf::Joint::FLOATING;
        next_q += free ? 7 : 1;
        next_v += free ? 6 : 1;
      }
      const bool limited =
          uj->limits && (uj->type == urdf::Joint::REVOLUTE || uj->type == urdf::Joint::PRISMATIC);
      expectBound(e.at("lower"), limited, limited ? uj->limits->lower : 0.0, "lower");
      expectBound(e.at("upper"), limited, limited ? uj->limits->upper : 0.0, "upper");
      const bool has_velocity = uj->limits && uj->limits->velocity > 0;
      expectBound(e.at("velocity_limit"), has_velocity, has_velocity ? uj->limits->velocity : 0.0,
                  "velocity_limit");
    }
    EXPECT_EQ(m["nq"].get<int>(), next_q);
    EXPECT_EQ(m["nv"].get<int>(), next_v);

    // Bodies: one per link with collision geometry, in link order.
    std::vector<std::string> expected_bodies;
    for (const auto& link : expected_links) {
      const urdf::LinkConstSharedPtr ul = u->getLink(link);
      if (!ul->collision_array.empty() || ul->collision) expected_bodies.push_back(link);
    }
    const json& bodies = m["bodies"];
    ASSERT_TRUE(bodies.is_array());
    std::vector<std::string> body_links;
    for (const auto& b : bodies) {
      const std::string link = b.at("link").get<std::string>();
      body_links.push_back(link);
      SCOPED_TRACE("body " + link);
      const int points = b.at("points").get<int>();
      const int hull = b.at("hull_vertices").get<int>();
      EXPECT_GE(hull, 4);
      EXPECT_LE(hull, points);
      const Eigen::Vector3d lo = vec3(b.at("aabb").at("min")), hi = vec3(b.at("aabb").at("max"));
      EXPECT_TRUE(((hi - lo).array() > 0.0).all()) << lo.transpose() << " / " << hi.transpose();
    }
    EXPECT_EQ(body_links, expected_bodies);
  }
}

/// KDL joint positions for our configuration q, from the slots and mimic data of the CLI's JSON
/// (not from our library's forward kinematics).
void fillJointPositions(const json& model_json, const model::Model& m, const Eigen::VectorXd& q,
                        model::Data& data) {
  std::map<std::string, int> q_of;
  for (const auto& e : model_json["joints"])
    if (!e["q_index"].is_null()) q_of[e["name"].get<std::string>()] = e["q_index"].get<int>();
  for (const auto& e : model_json["joints"]) {
    const std::string name = e["name"].get<std::string>();
    if (e["type"] == "floating") continue;
    double value;
    if (e.contains("mimic"))
      value = e["mimic"]["multiplier"].get<double>() * q[q_of.at(e["mimic"]["joint"])] +
              e["mimic"]["offset"].get<double>();
    else
      value = q[q_of.at(name)];
    data.joint_position[m.jointIndex(name)] = value;
  }
}

/// A random configuration within the limits the CLI reports (continuous in [-pi, pi]), with a
/// random base pose and unit quaternion when floating.
Eigen::VectorXd randomQ(const json& model_json, bool floating, std::mt19937& rng) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::normal_distribution<double> normal(0.0, 1.0);
  Eigen::VectorXd q = Eigen::VectorXd::Zero(model_json["nq"].get<int>());
  if (floating) {
    for (int k = 0; k < 3; ++k)
      q[k] = 2.0 * unit(rng) - 1.0;
    Eigen::Vector4d g(normal(rng), normal(rng), normal(rng), normal(rng));
    q.segment<4>(3) = g.normalized();
  }
  for (const auto& e : model_json["joints"]) {
    if (e["q_index"].is_null()) continue;
    const double lo = e["lower"].is_null() ? -M_PI : e["lower"].get<double>();
    const double hi = e["upper"].is_null() ? M_PI : e["upper"].get<double>();
    q[e["q_index"].get<int>()] = lo + (hi - lo) * unit(rng);
  }
  return q;
}

std::string formatQ(const Eigen::VectorXd& q) {
  std::ostringstream s;
  s << std::setprecision(17);
  for (int i = 0; i < q.size(); ++i)
    s << (i ? "," : "") << q[i];
  return s.str();
}

void checkFkAgainstKdl(const testing::TestRobot& robot, bool floating, unsigned seed) {
  const json mj = runJson("model " + robotOptions(robot, floating) + " --json");
  ASSERT_TRUE(mj.is_object());
  const int nv = mj["nv"].get<int>();

  // Our model in-process only for the oracle's by-name column mapping; checked to agree with
  // the CLI's slots first.
  model::LoadOptions options;
  if (!robot.package_name.empty()) options.package_paths.add(robot.package_name, robot.package_dir);
  options.floating_base = floating;
  options.load_geometry = false;
  const model::RobotDescription desc = model::loadUrdf(robot.urdf, options);
  const model::Model& m = desc.model;
  ASSERT_EQ(m.nv, nv);
  for (const auto& e : mj["joints"]) {
    const int ji = m.jointIndex(e["name"].get<std::string>());
    ASSERT_GE(ji, 0);
    EXPECT_EQ(m.joints[ji].v_index, e["v_index"].is_null() ? -1 : e["v_index"].get<int>());
  }
  const testing::KdlOracle kdl(readFile(robot.urdf), m);

  std::string jacobian_options;
  for (const auto& l : mj["links"])
    jacobian_options += " --jacobian " + shellQuote(l.get<std::string>());

  std::mt19937 rng(seed);
  model::Data data(m);
  double worst_pose = 0, worst_jac = 0, worst_quat_norm = 0;
  int compared = 0;
  for (int k = 0; k < kConfigurations; ++k) {
    const Eigen::VectorXd q = randomQ(mj, floating, rng);
    const json fk = runJson("fk " + robotOptions(robot, floating) + " --q " +
                            shellQuote(formatQ(q)) + jacobian_options + " --json");
    ASSERT_TRUE(fk.is_object());
    ASSERT_TRUE(fk.contains("frames"));
    ASSERT_TRUE(fk.contains("jacobians"));
    EXPECT_EQ(fk["frames"].size(), mj["links"].size());
    EXPECT_EQ(fk["jacobians"].size(), mj["links"].size());

    fillJointPositions(mj, m, q, data);
    const KDL::JntArray qk = kdl.toKdl(data);
    Eigen::Matrix3d Rb = Eigen::Matrix3d::Identity();
    Eigen::Vector3d pb = Eigen::Vector3d::Zero();
    if (floating) {
      Rb = Eigen::Quaterniond(q[6], q[3], q[4], q[5]).toRotationMatrix();
      pb = q.head<3>();
    }
    for (const auto& lj : mj["links"]) {
      const std::string link = lj.get<std::string>();
      if (!kdl.hasSegment(link)) continue;
      ++compared;
      ASSERT_TRUE(fk["frames"].contains(link)) << link;
      const json& frame = fk["frames"][link];
      const Eigen::Vector3d p_cli = vec3(frame.at("position"));
      const json& qj = frame.at("quaternion");
      ASSERT_EQ(qj.size(), 4u);
      const Eigen::Quaterniond quat(qj[3].get<double>(), qj[0].get<double>(), qj[1].get<double>(),
                                    qj[2].get<double>());  // [x, y, z, w] on the command line
      worst_quat_norm = std::max(worst_quat_norm, std::abs(quat.norm() - 1.0));
      const Eigen::Matrix3d R_cli = quat.normalized().toRotationMatrix();

      Eigen::Matrix3d Rk;
      Eigen::Vector3d pk;
      kdl.pose(qk, link, Rk, pk);
      const Eigen::Matrix3d R_expected = Rb * Rk;
      const Eigen::Vector3d p_expected = pb + Rb * pk;
      worst_pose = std::max({worst_pose, (p_cli - p_expected).cwiseAbs().maxCoeff(),
                             (R_cli - R_expected).cwiseAbs().maxCoeff()});

      // Jacobian: KDL's joint columns (URDF-root frame) rotated into the world; the free-flyer's
      // columns for a base-frame twist (Pinocchio): v_lin -> Rb, w -> -[p - pb]x Rb and Rb.
      const json& rows = fk["jacobians"][link];
      ASSERT_EQ(rows.size(), 6u);
      Eigen::MatrixXd J_cli(6, nv);
      for (int r = 0; r < 6; ++r) {
        ASSERT_EQ(rows[r].size(), static_cast<size_t>(nv));
        for (int c = 0; c < nv; ++c)
          J_cli(r, c) = rows[r][c].get<double>();
      }
      const Eigen::MatrixXd Jk = kdl.jacobian(qk, link);
      Eigen::MatrixXd J_expected = Eigen::MatrixXd::Zero(6, nv);
      const int first = floating ? 6 : 0;
      J_expected.topRows<3>().rightCols(nv - first) = Rb * Jk.topRows<3>().rightCols(nv - first);
      J_expected.bottomRows<3>().rightCols(nv - first) =
          Rb * Jk.bottomRows<3>().rightCols(nv - first);
      if (floating) {
        J_expected.block<3, 3>(0, 0) = Rb;
        J_expected.block<3, 3>(0, 3) = -skew(p_expected - pb) * Rb;
        J_expected.block<3, 3>(3, 3) = Rb;
      }
      worst_jac = std::max(worst_jac, (J_cli - J_expected).cwiseAbs().maxCoeff());
    }
  }
  std::cout << "[ CLI/KDL  ] " << robot.name << (floating ? " floating" : " fixed") << ": "
            << compared << " link frames, worst pose error " << worst_pose
            << ", worst Jacobian error " << worst_jac << "\n";
  EXPECT_GE(compared, kConfigurations * (static_cast<int>(mj["links"].size()) - 1));
  EXPECT_LT(worst_quat_norm, 1e-12);
  EXPECT_LT(worst_pose, kKdlTolerance) << robot.name << (floating ? " floating" : " fixed");
  EXPECT_LT(worst_jac, kKdlTolerance) << robot.name << (floating ? " floating" : " fixed");
}

TEST_P(CliOnRobot, FixedBaseFkAndJacobiansMatchKdl) {
  checkFkAgainstKdl(*robot_, false, 11);
}

TEST_P(CliOnRobot, FloatingBaseFkAndJacobiansMatchKdlComposedWithTheBase) {
  checkFkAgainstKdl(*robot_, true, 22);
}

INSTANTIATE_TEST_SUITE_P(Robots, CliOnRobot,
                         ::testing::Values("small", "humanoid", "jvrc1", "talos", "panda", "ur5"),
                         [](const ::testing::TestParamInfo<std::string>& p) { return p.param; });

TEST(ModelCli, SmallUrdfBodiesHaveTheExpectedPointsAndBoxes) {
  const auto robot = robotByName("small");
  const json m = runJson("model " + robotOptions(*robot, false) + " --json");
  ASSERT_TRUE(m.is_object());
  std::map<std::string, json> bodies;
  for (const auto& b : m["bodies"])
    bodies[b["link"].get<std::string>()] = b;
  ASSERT_EQ(bodies.size(), 3u);  // base, turntable, follower; slider, arm and tool have none

  // A 0.2 x 0.4 x 0.6 box shifted by 0.1 along x: its 8 corners.
  const json& base = bodies.at("base");
  EXPECT_EQ(base["points"], 8);
  EXPECT_EQ(base["hull_vertices"], 8);
  EXPECT_LT((vec3(base["aabb"]["min"]) - Eigen::Vector3d(0.0, -0.2, -0.3)).norm(), 1e-12);
  EXPECT_LT((vec3(base["aabb"]["max"]) - Eigen::Vector3d(0.2, 0.2, 0.3)).norm(), 1e-12);

  // Two 2 cm cubes at z = +-0.1 form one body: 16 points; their hull is the box spanning both,
  // whose 8 corners are the outer corners (the inner ones lie on its edges).
  const json& follower = bodies.at("follower");
  EXPECT_EQ(follower["points"], 16);
  EXPECT_EQ(follower["hull_vertices"], 8);
  EXPECT_LT((vec3(follower["aabb"]["min"]) - Eigen::Vector3d(-0.01, -0.01, -0.11)).norm(), 1e-12);
  EXPECT_LT((vec3(follower["aabb"]["max"]) - Eigen::Vector3d(0.01, 0.01, 0.11)).norm(), 1e-12);

  // The sphere's points bound it: the box reaches at least the radius on every axis.
  const json& sphere = bodies.at("turntable");
  for (int k = 0; k < 3; ++k) {
    EXPECT_LE(sphere["aabb"]["min"][k].get<double>(), -0.05 + 1e-12);
    EXPECT_GE(sphere["aabb"]["max"][k].get<double>(), 0.05 - 1e-12);
    EXPECT_LT(sphere["aabb"]["max"][k].get<double>(), 0.1);
  }

  // Continuous joint: unbounded, no velocity limit written. Prismatic mimic: no slots.
  std::map<std::string, json> joints;
  for (const auto& j : m["joints"])
    joints[j["name"].get<std::string>()] = j;
  EXPECT_TRUE(joints.at("z_spin")["lower"].is_null());
  EXPECT_TRUE(joints.at("z_spin")["upper"].is_null());
  EXPECT_TRUE(joints.at("z_spin")["velocity_limit"].is_null());
  EXPECT_EQ(joints.at("lift_mimic")["type"], "prismatic");
  EXPECT_TRUE(joints.at("lift_mimic")["q_index"].is_null());
  EXPECT_EQ(joints.at("lift_mimic")["mimic"]["joint"], "lift");
  EXPECT_DOUBLE_EQ(joints.at("lift_mimic")["mimic"]["multiplier"].get<double>(), -0.5);
  EXPECT_DOUBLE_EQ(joints.at("lift_mimic")["mimic"]["offset"].get<double>(), 0.02);
  EXPECT_EQ(m["nq"], 3);  // z_spin, lift, elbow
}

TEST(ModelCli, Jvrc1HasTenMimicJointsAndABodyPerCollisionLink) {
  const auto robot = testing::sharedRobot("jvrc1");
  if (!robot) GTEST_SKIP() << "JVRC-1 not found: set CLEARANCE_SHARED to the shared/ folder";
  const json m = runJson("model " + robotOptions(*robot, false) + " --json");
  ASSERT_TRUE(m.is_object());
  int mimics = 0, slotted = 0;
  for (const auto& j : m["joints"]) {
    if (j.contains("mimic")) {
      ++mimics;
      EXPECT_TRUE(j["q_index"].is_null()) << j["name"];
      EXPECT_TRUE(j["v_index"].is_null()) << j["name"];
    } else {
      ++slotted;
    }
  }
  EXPECT_EQ(mimics, 10);
  EXPECT_EQ(m["nq"].get<int>(), slotted);
  EXPECT_EQ(m["nv"].get<int>(), slotted);

  const urdf::ModelInterfaceSharedPtr u = urdf::parseURDF(readFile(robot->urdf));
  ASSERT_TRUE(u);
  std::vector<urdf::LinkSharedPtr> links;
  u->getLinks(links);
  size_t with_collision = 0;
  for (const auto& l : links)
    with_collision += (!l->collision_array.empty() || l->collision) ? 1 : 0;
  EXPECT_GT(with_collision, 0u);
  EXPECT_EQ(m["bodies"].size(), with_collision);
  for (const auto& b : m["bodies"]) {
    EXPECT_LE(b["hull_vertices"].get<int>(), b["points"].get<int>()) << b["link"];
    EXPECT_GE(b["hull_vertices"].get<int>(), 4) << b["link"];
  }
}

// ---- Bad input: exit code 2, nothing on stdout, one message naming what is wrong. ----

class CliBadInput : public ::testing::Test {
 protected:
  void SetUp() override { dir_ = testing::makeTempDir("cli-bad"); }

  std::string write(const std::string& name, const std::string& text) {
    const std::string path = dir_ + "/" + name;
    writeFile(path, text);
    return path;
  }

  /// Runs the CLI and checks exit code 2, an empty stdout and a stderr holding every `needle`.
  void expectRefused(const std::string& args, const std::vector<std::string>& needles) {
    const CliResult r = runCli(args);
    EXPECT_EQ(r.exit_code, 2) << "clearance " << args << "\nstderr: " << r.err;
    EXPECT_TRUE(r.out.empty()) << "stdout: " << r.out;
    EXPECT_FALSE(r.err.empty());
    for (const auto& n : needles)
      EXPECT_NE(r.err.find(n), std::string::npos)
          << "stderr of 'clearance " << args << "' does not name '" << n << "':\n"
          << r.err;
  }

  std::string dir_;
};

std::string oneLinkUrdf(const std::string& collision_geometry) {
  return "<robot name=\"r\"><link name=\"body_a\"><collision><geometry>" + collision_geometry +
         "</geometry></collision></link></robot>\n";
}

TEST_F(CliBadInput, MissingUrdf) {
  const std::string path = dir_ + "/does_not_exist.urdf";
  for (const char* verb : {"model", "fk"})
    expectRefused(std::string(verb) + " --urdf " + shellQuote(path) +
                      (verb == std::string("fk") ? " --q 0" : "") + " --json",
                  {path, "no such file"});
}

TEST_F(CliBadInput, MissingUrdfOption) {
  expectRefused("model --json", {"--urdf"});
}

TEST_F(CliBadInput, MalformedUrdf) {
  const std::string path =
      write("broken.urdf", "<robot name=\"r\">\n<link name=\"a\">\n</robot>\n");
  expectRefused("model --urdf " + shellQuote(path) + " --json", {path, "line"});
}

TEST_F(CliBadInput, UrdfThatIsNotARobot) {
  const std::string path = write("not_a_robot.urdf", "<robbot name=\"r\"/>\n");
  expectRefused("model --urdf " + shellQuote(path) + " --json", {path, "robot"});
}

TEST_F(CliBadInput, UrdfdomErrorsCarryTheFileName) {
  // urdfdom's own messages do not name the file: the CLI's must.
  const std::string ghost = write("ghost.urdf", R"(<robot name="r"><link name="a"/><link name="b"/>
  <joint name="j_ghost" type="revolute"><parent link="ghost_link"/><child link="b"/>
    <limit lower="0" upper="1" velocity="1" effort="1"/></joint></robot>
)");
  expectRefused("model --urdf " + shellQuote(ghost) + " --json", {ghost, "j_ghost", "ghost_link"});
  const std::string screw = write("screw.urdf", R"(<robot name="r"><link name="a"/><link name="b"/>
  <joint name="j_screw" type="screw"><parent link="a"/><child link="b"/></joint></robot>
)");
  expectRefused("model --urdf " + shellQuote(screw) + " --json", {screw, "j_screw", "screw"});
}

TEST_F(CliBadInput, UnknownPackage) {
  const std::string path =
      write("pkg.urdf", oneLinkUrdf("<mesh filename=\"package://no_such_pkg/meshes/a.stl\"/>"));
  expectRefused("model --urdf " + shellQuote(path) + " --json", {path, "body_a", "no_such_pkg"});
}

TEST_F(CliBadInput, MissingMesh) {
  const std::string path =
      write("mesh.urdf", oneLinkUrdf("<mesh filename=\"meshes/absent.stl\"/>"));
  expectRefused("model --urdf " + shellQuote(path) + " --json", {path, "body_a", "absent.stl"});
}

TEST_F(CliBadInput, UnreadableMesh) {
  write("garbage.stl", "this is not a mesh\n");
  const std::string path = write("garbage.urdf", oneLinkUrdf("<mesh filename=\"garbage.stl\"/>"));
  expectRefused("model --urdf " + shellQuote(path) + " --json", {path, "body_a", "garbage.stl"});
}

TEST_F(CliBadInput, UnknownGeometry) {
  const std::string path =
      write("capsule.urdf", oneLinkUrdf("<capsule radius=\"0.1\" length=\"0.3\"/>"));
  expectRefused("model --urdf " + shellQuote(path) + " --json", {path, "body_a", "capsule"});
}

TEST_F(CliBadInput, LinkWithTwoParents) {
  const std::string path = write("loop.urdf", R"(<robot name="loop">
  <link name="a"/><link name="b"/><link name="c"/>
  <joint name="a_to_b" type="fixed"><parent link="a"/><child link="b"/></joint>
  <joint name="a_to_c" type="fixed"><parent link="a"/><child link="c"/></joint>
  <joint name="b_to_c" type="fixed"><parent link="b"/><child link="c"/></joint>
</robot>
)");
  for (const char* verb : {"model", "fk"})
    expectRefused(std::string(verb) + " --urdf " + shellQuote(path) +
                      (verb == std::string("fk") ? " --q 0" : "") + " --json",
                  {path, "'c'", "a_to_c", "b_to_c"});
}

// `pub obstacle add` checks the obstacle as the world keeper would, before DDS starts: the
// obstacle topic has no reply that could carry a refusal back.
TEST_F(CliBadInput, PubObstacleRefusesABadObstacleBeforeSending) {
  const std::string config = shellQuote(testing::sourceDir() + "/config/deployments/humanoid.yaml");
  const std::string add = "pub obstacle add --config " + config + " --name b --timeout 1 ";
  expectRefused(add + "--radius -1", {"obstacle 'b'", "radius: expected > 0"});
  expectRefused(add + "--position 0,0,1", {"radius: expected > 0"});  // no radius
  expectRefused(add + "--shape box --size 1,0,1", {"half_extents: expected three values > 0"});
  expectRefused(add + "--shape capsule --radius 0.1 --length -1", {"length >= 0"});
  expectRefused(add + "--radius 0.1 --activation -0.1", {"activation_distance: expected >= 0"});
}

class CliBadConfiguration : public CliBadInput {
 protected:
  void SetUp() override {
    CliBadInput::SetUp();
    const json m = runJson("model " + robotOptions(humanoid_, false) + " --json");
    ASSERT_TRUE(m.is_object());
    nq_ = m["nq"].get<int>();
    ASSERT_GT(nq_, 2);
  }
  std::string zeros(int n) const {
    std::string s;
    for (int i = 0; i < n; ++i)
      s += i ? ",0" : "0";
    return s;
  }
  testing::TestRobot humanoid_ = testing::defaultHumanoid();
  int nq_ = 0;
};

TEST_F(CliBadConfiguration, WrongSize) {
  expectRefused("fk " + robotOptions(humanoid_, false) + " --q 0,0 --json",
                {"--q", "2 values", std::to_string(nq_)});
  expectRefused("fk " + robotOptions(humanoid_, true) + " --q " + zeros(nq_) + " --json",
                {"--q", std::to_string(nq_) + " values", std::to_string(nq_ + 7)});
}

TEST_F(CliBadConfiguration, NanOrNotANumber) {
  expectRefused("fk " + robotOptions(humanoid_, false) + " --q nan," + zeros(nq_ - 1) + " --json",
                {"--q", "nan"});
  expectRefused("fk " + robotOptions(humanoid_, false) + " --q " + zeros(nq_ - 1) + ",abc --json",
                {"--q", "abc"});
}

TEST_F(CliBadConfiguration, NonUnitQuaternion) {
  // x y z, then qx qy qz qw = 0 0 0 2.
  expectRefused(
      "fk " + robotOptions(humanoid_, true) + " --q 0,0,0,0,0,0,2," + zeros(nq_) + " --json",
      {"--q", "quaternion", "norm 2"});
}

TEST_F(CliBadConfiguration, UnknownOption) {
  expectRefused("model " + robotOptions(humanoid_, false) + " --bogus --json", {"--bogus"});
  expectRefused("fk " + robotOptions(humanoid_, false) + " --q " + zeros(nq_) + " --bogus=3",
                {"--bogus"});
}

TEST_F(CliBadConfiguration, UnknownJacobianLink) {
  expectRefused("fk " + robotOptions(humanoid_, false) + " --q " + zeros(nq_) +
                    " --jacobian no_such_link --json",
                {"--jacobian", "no_such_link"});
}

TEST_F(CliBadConfiguration, MalformedPackagePath) {
  expectRefused("model " + robotOptions(humanoid_, false) + " --package-path nodir --json",
                {"nodir"});
}

}  // namespace
}  // namespace clearance
