#include "clearance/model/kinematics.hpp"

#include <cmath>
#include <random>
#include <sstream>

#include "clearance/model/error.hpp"

namespace clearance::model {
namespace {

Eigen::Matrix3d skew(const Eigen::Vector3d& w) {
  Eigen::Matrix3d S;
  S << 0.0, -w.z(), w.y(), w.z(), 0.0, -w.x(), -w.y(), w.x(), 0.0;
  return S;
}

/// The name of the joint that owns slot `index` of q (or v when `velocity`).
std::string slotOwner(const Model& model, int index, bool velocity) {
  for (const Joint& j : model.joints) {
    const int first = velocity ? j.v_index : j.q_index;
    const int count = velocity ? j.nv() : j.nq();
    if (first >= 0 && index >= first && index < first + count) {
      if (j.type != JointType::Floating) return "joint '" + j.name + "'";
      static const char* kQ[] = {"x", "y", "z", "qx", "qy", "qz", "qw"};
      static const char* kV[] = {"vx", "vy", "vz", "wx", "wy", "wz"};
      return "free-flyer '" + j.name + "' " + (velocity ? kV : kQ)[index - first];
    }
  }
  return "no joint";
}

/// Throws ModelError naming the first non-finite entry of q (or v) and the joint that owns it.
void requireFinite(const Model& model, const Eigen::VectorXd& x, bool velocity,
                   const std::string& what) {
  for (int i = 0; i < x.size(); ++i) {
    if (std::isfinite(x[i])) continue;
    std::ostringstream msg;
    msg << what << ": " << (velocity ? "v[" : "q[") << i << "] (" << slotOwner(model, i, velocity)
        << ") is " << x[i] << ", expected a finite number";
    throw ModelError(msg.str());
  }
}

/// Scalar position of a 1-dof joint (mimic joints follow their leader).
inline double jointValue(const Model& model, const Joint& j,
                         const Eigen::Ref<const Eigen::VectorXd>& q) {
  if (j.mimic)
    return j.mimic->multiplier * q[model.joints[j.mimic->leader].q_index] + j.mimic->offset;
  return q[j.q_index];
}

/// Zeroes a Jacobian: as one contiguous block when it is (a Ref's run-time stride otherwise
/// makes Eigen zero it column by column, which dominated the Jacobian time).
inline void setZeroFast(Eigen::Ref<Eigen::MatrixXd> J) {
  if (J.outerStride() == J.rows())
    Eigen::Map<Eigen::VectorXd>(J.data(), J.size()).setZero();
  else
    J.setZero();
}

/// The link's supporting joints (Model::support_table).
struct SupportRange {
  const Model::SupportEntry* first;
  const Model::SupportEntry* last;
  const Model::SupportEntry* begin() const { return first; }
  const Model::SupportEntry* end() const { return last; }
};
inline SupportRange supportOf(const Model& model, int link) {
  const Model::SupportEntry* base = model.support_table.data();
  return {base + model.support_offset[link], base + model.support_offset[link + 1]};
}

/// SO(3) exponential and the left Jacobian V of SE(3)'s exponential, for a rotation vector w.
void so3ExpAndV(const Eigen::Vector3d& w, Eigen::Matrix3d& R, Eigen::Matrix3d& V) {
  const double theta2 = w.squaredNorm();
  const Eigen::Matrix3d W = skew(w);
  const Eigen::Matrix3d W2 = W * W;
  double a, b, c;  // R = I + a W + b W², V = I + b W + c W²
  if (theta2 < 1e-10) {
    // Taylor series; the next terms are below 1e-20 at this angle.
    a = 1.0 - theta2 / 6.0;
    b = 0.5 - theta2 / 24.0;
    c = 1.0 / 6.0 - theta2 / 120.0;
  } else {
    const double theta = std::sqrt(theta2);
    a = std::sin(theta) / theta;
    b = (1.0 - std::cos(theta)) / theta2;
    c = (theta - std::sin(theta)) / (theta2 * theta);
  }
  R = Eigen::Matrix3d::Identity() + a * W + b * W2;
  V = Eigen::Matrix3d::Identity() + b * W + c * W2;
}

}  // namespace

void checkConfiguration(const Model& model, const Eigen::VectorXd& q, const std::string& what,
                        double quaternion_tolerance) {
  if (q.size() != model.nq) {
    std::ostringstream msg;
    msg << what << ": configuration has " << q.size() << " values, expected nq = " << model.nq
        << (model.floating_base ? " (7 for the free-flyer, then one per joint)"
                                : " (one per joint)");
    throw ModelError(msg.str());
  }
  requireFinite(model, q, /*velocity=*/false, what);
  for (const Joint& j : model.joints) {
    if (j.type != JointType::Floating || j.q_index < 0) continue;
    const double norm = q.segment<4>(j.q_index + 3).norm();
    if (std::abs(norm - 1.0) > quaternion_tolerance) {
      std::ostringstream msg;
      msg << what << ": the quaternion of free-flyer '" << j.name << "' (q[" << j.q_index + 3
          << ".." << j.q_index + 6 << "]) has norm " << norm << ", expected 1 within "
          << quaternion_tolerance;
      throw ModelError(msg.str());
    }
  }
}

void checkVelocity(const Model& model, const Eigen::VectorXd& v, const std::string& what) {
  if (v.size() != model.nv) {
    std::ostringstream msg;
    msg << what << ": velocity has " << v.size() << " values, expected nv = " << model.nv;
    throw ModelError(msg.str());
  }
  requireFinite(model, v, /*velocity=*/true, what);
}

void forwardKinematics(const Model& model, Data& data,
                       const Eigen::Ref<const Eigen::VectorXd>& q) noexcept {
  const int n = model.nlinks();
  for (int i = 0; i < n; ++i) {
    const Joint& j = model.joints[i];
    Eigen::Matrix3d& R = data.link_rotation[i];
    Eigen::Vector3d& p = data.link_position[i];
    if (j.parent_link < 0) {
      R = j.placement.rotation;
      p = j.placement.translation;
    } else {
      const Eigen::Matrix3d& Rp = data.link_rotation[j.parent_link];
      p = data.link_position[j.parent_link] + Rp * j.placement.translation;
      if (j.placement_without_rotation)
        R = Rp;
      else
        R = Rp * j.placement.rotation;
    }
    switch (j.type) {
      case JointType::Fixed:
        break;
      case JointType::Revolute:
      case JointType::Continuous: {
        const double angle = jointValue(model, j, q);
        data.joint_position[i] = angle;
        data.joint_axis_world[i] = R * j.axis;  // the rotation leaves its own axis unchanged
        if (j.unit_axis >= 0) {
          // R * Rot(axis k, ±angle) only mixes the two other columns of R.
          const double c = std::cos(angle), s = j.unit_axis_sign * std::sin(angle);
          const int a = (j.unit_axis + 1) % 3, b = (j.unit_axis + 2) % 3;
          const Eigen::Vector3d ca = R.col(a), cb = R.col(b);
          R.col(a) = c * ca + s * cb;
          R.col(b) = c * cb - s * ca;
        } else {
          R = R * Eigen::AngleAxisd(angle, j.axis).toRotationMatrix();
        }
        break;
      }
      case JointType::Prismatic: {
        const double d = jointValue(model, j, q);
        data.joint_position[i] = d;
        data.joint_axis_world[i] = R * j.axis;
        p += d * data.joint_axis_world[i];
        break;
      }
      case JointType::Floating: {
        const int k = j.q_index;
        const Eigen::Quaterniond quat(q[k + 6], q[k + 3], q[k + 4], q[k + 5]);  // (w, x, y, z)
        p += R * q.segment<3>(k);
        R = R * quat.normalized().toRotationMatrix();
        break;
      }
    }
  }
}

void addPointJacobian(const Model& model, const Data& data, int link, const Eigen::Vector3d& p,
                      double weight, Eigen::Ref<Eigen::MatrixXd> J) noexcept {
  for (const Model::SupportEntry& e : supportOf(model, link)) {
    const int ji = e.joint;
    const int col = e.column;
    const double factor = e.factor * weight;
    switch (e.type) {
      case JointType::Revolute:
      case JointType::Continuous: {
        const Eigen::Vector3d& a = data.joint_axis_world[ji];
        J.col(col).head<3>() += factor * a.cross(p - data.link_position[ji]);
        break;
      }
      case JointType::Prismatic:
        J.col(col).head<3>() += factor * data.joint_axis_world[ji];
        break;
      case JointType::Floating: {
        const Eigen::Matrix3d& R = data.link_rotation[ji];
        J.block<3, 3>(0, col) += factor * R;
        J.block<3, 3>(0, col + 3) -= factor * skew(p - data.link_position[ji]) * R;
        break;
      }
      case JointType::Fixed:
        break;
    }
  }
}

void pointJacobian(const Model& model, const Data& data, int link, const Eigen::Vector3d& p,
                   Eigen::Ref<Eigen::MatrixXd> J) noexcept {
  setZeroFast(J);
  addPointJacobian(model, data, link, p, 1.0, J);
}

void linkJacobian(const Model& model, const Data& data, int link,
                  Eigen::Ref<Eigen::MatrixXd> J) noexcept {
  setZeroFast(J);
  const Eigen::Vector3d& p = data.link_position[link];
  for (const Model::SupportEntry& e : supportOf(model, link)) {
    const int ji = e.joint;
    const int col = e.column;
    const double factor = e.factor;
    switch (e.type) {
      case JointType::Revolute:
      case JointType::Continuous: {
        const Eigen::Vector3d& a = data.joint_axis_world[ji];
        J.col(col).head<3>() += factor * a.cross(p - data.link_position[ji]);
        J.col(col).tail<3>() += factor * a;
        break;
      }
      case JointType::Prismatic:
        J.col(col).head<3>() += factor * data.joint_axis_world[ji];
        break;
      case JointType::Floating: {
        const Eigen::Matrix3d& R = data.link_rotation[ji];
        J.block<3, 3>(0, col) += R;
        J.block<3, 3>(0, col + 3) -= skew(p - data.link_position[ji]) * R;
        J.block<3, 3>(3, col + 3) += R;
        break;
      }
      case JointType::Fixed:
        break;
    }
  }
}

void addProjectedPointJacobian(const Model& model, const Data& data, int link,
                               const Eigen::Vector3d& p, const Eigen::Vector3d& n, double weight,
                               Eigen::Ref<Eigen::VectorXd> g) noexcept {
  for (const Model::SupportEntry& e : supportOf(model, link)) {
    const int ji = e.joint;
    const int col = e.column;
    const double factor = e.factor * weight;
    switch (e.type) {
      case JointType::Revolute:
      case JointType::Continuous:
        // n · (a × r) = a · (r × n)
        g[col] += factor * data.joint_axis_world[ji].dot((p - data.link_position[ji]).cross(n));
        break;
      case JointType::Prismatic:
        g[col] += factor * data.joint_axis_world[ji].dot(n);
        break;
      case JointType::Floating: {
        const Eigen::Matrix3d& R = data.link_rotation[ji];
        g.segment<3>(col) += factor * (R.transpose() * n);
        g.segment<3>(col + 3) += factor * (R.transpose() * (p - data.link_position[ji]).cross(n));
        break;
      }
      case JointType::Fixed:
        break;
    }
  }
}

Eigen::Vector3d centerOfMass(const Model& model, const Data& data) noexcept {
  if (model.total_mass <= 0.0) return Eigen::Vector3d::Zero();
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (int i = 0; i < model.nlinks(); ++i) {
    const Link& l = model.links[i];
    if (l.mass <= 0.0) continue;
    sum += l.mass * (data.link_position[i] + data.link_rotation[i] * l.com);
  }
  return sum / model.total_mass;
}

void centerOfMassJacobian(const Model& model, const Data& data,
                          Eigen::Ref<Eigen::MatrixXd> J) noexcept {
  setZeroFast(J);
  if (model.total_mass <= 0.0) return;
  for (int i = 0; i < model.nlinks(); ++i) {
    const Link& l = model.links[i];
    if (l.mass <= 0.0) continue;
    const Eigen::Vector3d c = data.link_position[i] + data.link_rotation[i] * l.com;
    addPointJacobian(model, data, i, c, l.mass / model.total_mass, J);
  }
}

void integrate(const Model& model, const Eigen::Ref<const Eigen::VectorXd>& q,
               const Eigen::Ref<const Eigen::VectorXd>& v, double dt,
               Eigen::Ref<Eigen::VectorXd> q_next) noexcept {
  for (const Joint& j : model.joints) {
    if (j.q_index < 0) continue;
    if (j.type != JointType::Floating) {
      q_next[j.q_index] = q[j.q_index] + dt * v[j.v_index];
      continue;
    }
    // Free-flyer: T_next = T * exp(dt * twist), the twist (linear, angular) in the base frame.
    const int k = j.q_index;
    const Eigen::Vector3d position = q.segment<3>(k);
    const Eigen::Quaterniond quat =
        Eigen::Quaterniond(q[k + 6], q[k + 3], q[k + 4], q[k + 5]).normalized();
    Eigen::Matrix3d dR, V;
    so3ExpAndV(dt * v.segment<3>(j.v_index + 3), dR, V);
    const Eigen::Matrix3d R = quat.toRotationMatrix();
    const Eigen::Vector3d next_position = position + R * (V * (dt * v.segment<3>(j.v_index)));
    Eigen::Quaterniond next_quat(R * dR);
    next_quat.normalize();
    if (next_quat.dot(quat) < 0.0) next_quat.coeffs() = -next_quat.coeffs();  // stay continuous
    q_next.segment<3>(k) = next_position;
    q_next[k + 3] = next_quat.x();
    q_next[k + 4] = next_quat.y();
    q_next[k + 5] = next_quat.z();
    q_next[k + 6] = next_quat.w();
  }
}

void difference(const Model& model, const Eigen::Ref<const Eigen::VectorXd>& q0,
                const Eigen::Ref<const Eigen::VectorXd>& q1,
                Eigen::Ref<Eigen::VectorXd> v) noexcept {
  for (const Joint& j : model.joints) {
    if (j.q_index < 0) continue;
    if (j.type != JointType::Floating) {
      v[j.v_index] = q1[j.q_index] - q0[j.q_index];
      continue;
    }
    // Free-flyer: the base-frame twist whose exponential takes T0 to T1, log(T0⁻¹ T1), so that
    // integrate(q0, difference(q0, q1), 1) == q1.
    const int k = j.q_index;
    const Eigen::Quaterniond quat0 =
        Eigen::Quaterniond(q0[k + 6], q0[k + 3], q0[k + 4], q0[k + 5]).normalized();
    const Eigen::Quaterniond quat1 =
        Eigen::Quaterniond(q1[k + 6], q1[k + 3], q1[k + 4], q1[k + 5]).normalized();
    const Eigen::Matrix3d R0 = quat0.toRotationMatrix();
    const Eigen::AngleAxisd relative(R0.transpose() * quat1.toRotationMatrix());
    const Eigen::Vector3d w = relative.angle() * relative.axis();
    Eigen::Matrix3d dR, V;
    so3ExpAndV(w, dR, V);
    v.segment<3>(j.v_index) =
        V.inverse() * (R0.transpose() * (q1.segment<3>(k) - q0.segment<3>(k)));
    v.segment<3>(j.v_index + 3) = w;
  }
}

Eigen::VectorXd randomConfiguration(const Model& model, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  Eigen::VectorXd q = model.neutralConfiguration();
  for (const Joint& j : model.joints) {
    if (j.q_index < 0) continue;
    if (j.type == JointType::Floating) {
      for (int k = 0; k < 3; ++k)
        q[j.q_index + k] = unit(rng) - 0.5;
      // A normalised 4D Gaussian is uniform on the unit quaternions (and seeded, unlike
      // Eigen's UnitRandom, which draws from std::rand).
      Eigen::Vector4d g;
      std::normal_distribution<double> normal(0.0, 1.0);
      for (int k = 0; k < 4; ++k)
        g[k] = normal(rng);
      g.normalize();
      q.segment<4>(j.q_index + 3) = g;
      continue;
    }
    double lo = j.lower, hi = j.upper;
    if (!std::isfinite(lo) || !std::isfinite(hi)) {
      lo = -M_PI;
      hi = M_PI;
    }
    q[j.q_index] = lo + (hi - lo) * unit(rng);
  }
  return q;
}

}  // namespace clearance::model
