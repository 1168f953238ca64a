// clearance fk --urdf FILE [--package-path ...] [--floating-base] --q "v1,v2,..."
//              [--jacobian LINK]... --json
// Prints every link's world pose and, for each --jacobian LINK, its 6 x nv Jacobian (linear rows
// first, world-aligned, at the link frame's origin).

#include <Eigen/Geometry>
#include <iostream>

#include "clearance/model/kinematics.hpp"
#include "robot_args.hpp"

namespace clearance::cli {
namespace {

int runFk(const std::vector<std::string>& argv) {
  std::vector<std::string> flags = kRobotFlags;
  flags.push_back("json");
  std::vector<std::string> valued = kRobotValued;
  valued.push_back("q");
  valued.push_back("jacobian");
  const Args args(argv, flags, valued);
  const model::RobotDescription robot = loadRobotFromArgs(args, /*load_geometry=*/false);
  const model::Model& m = robot.model;

  const std::vector<double> values = parseNumberList(args.require("q"), "--q");
  const Eigen::VectorXd q =
      Eigen::Map<const Eigen::VectorXd>(values.data(), static_cast<Eigen::Index>(values.size()));
  model::checkConfiguration(m, q, "--q");

  std::vector<int> jacobian_links;
  for (const auto& name : args.all("jacobian")) {
    const int index = m.linkIndex(name);
    if (index < 0) throw UsageError("--jacobian: no link named '" + name + "' in the model");
    jacobian_links.push_back(index);
  }

  model::Data data(m);
  model::forwardKinematics(m, data, q);
  nlohmann::json out;
  nlohmann::json frames = nlohmann::json::object();
  for (int i = 0; i < m.nlinks(); ++i) {
    const Eigen::Quaterniond quat(data.link_rotation[i]);
    frames[m.links[i].name] = {{"position", toJson(data.link_position[i])},
                               {"quaternion", {quat.x(), quat.y(), quat.z(), quat.w()}}};
  }
  out["frames"] = frames;
  if (!jacobian_links.empty()) {
    nlohmann::json jacobians = nlohmann::json::object();
    Eigen::MatrixXd J(6, m.nv);
    for (int link : jacobian_links) {
      model::linkJacobian(m, data, link, J);
      nlohmann::json rows = nlohmann::json::array();
      for (int r = 0; r < 6; ++r) {
        nlohmann::json row = nlohmann::json::array();
        for (int c = 0; c < m.nv; ++c)
          row.push_back(J(r, c));
        rows.push_back(row);
      }
      jacobians[m.links[link].name] = rows;
    }
    out["jacobians"] = jacobians;
  }
  std::cout << (args.flag("json") ? out.dump() : out.dump(2)) << "\n";
  return 0;
}

}  // namespace

CLEARANCE_CLI_VERB("fk", "forward kinematics and link Jacobians at a configuration", runFk);

}  // namespace clearance::cli
