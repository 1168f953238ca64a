// Frame, centre-of-mass, posture and gaze tasks.
#include <Eigen/Geometry>

#include "clearance/control/tasks.hpp"
#include "clearance/model/kinematics.hpp"

namespace clearance::control {
namespace {

int countAxes(const AxisMask& axes) {
  int n = 0;
  for (bool a : axes)
    n += a ? 1 : 0;
  return n;
}

Eigen::Matrix3d skew(const Eigen::Vector3d& w) {
  Eigen::Matrix3d S;
  S << 0, -w.z(), w.y(), w.z(), 0, -w.x(), -w.y(), w.x(), 0;
  return S;
}

/// log(R) as a rotation vector, without allocating.
Eigen::Vector3d rotationLog(const Eigen::Matrix3d& R) {
  const Eigen::AngleAxisd aa(R);
  return aa.angle() * aa.axis();
}

/// Moves a 6 x nv origin Jacobian (linear rows first) to the point origin + r (world vector r).
void shiftToPoint(Eigen::MatrixXd& J, const Eigen::Vector3d& r) {
  const Eigen::Matrix3d S = skew(r);
  for (int c = 0; c < J.cols(); ++c)
    J.block<3, 1>(0, c) -= S * J.block<3, 1>(3, c);
}

}  // namespace

FrameTask::FrameTask(std::string name, const model::Model& model, int link, AxisMask axes,
                     double gain, Eigen::Vector3d offset, int reference_link)
    : Task(std::move(name), countAxes(axes), model.nv, gain),
      link_(link),
      reference_link_(reference_link),
      axes_(axes),
      offset_(std::move(offset)),
      full_(Eigen::MatrixXd::Zero(6, model.nv)),
      reference_full_(Eigen::MatrixXd::Zero(6, model.nv)) {}

void FrameTask::setTarget(const Eigen::Vector3d& position, const Eigen::Matrix3d& rotation,
                          const Eigen::Matrix<double, 6, 1>& velocity) {
  target_position_ = position;
  target_rotation_ = rotation;
  target_velocity_ = velocity;
}

void FrameTask::update(const TaskContext& c) noexcept {
  const model::Data& d = *c.kinematics;
  rotation_ = d.link_rotation[static_cast<std::size_t>(link_)];
  const Eigen::Vector3d r = rotation_ * offset_;
  position_ = d.link_position[static_cast<std::size_t>(link_)] + r;
  model::linkJacobian(*c.model, d, link_, full_);
  shiftToPoint(full_, r);

  Eigen::Vector3d target_p = target_position_;
  Eigen::Matrix3d target_R = target_rotation_;
  Eigen::Matrix<double, 6, 1> ff = target_velocity_;
  if (reference_link_ >= 0) {
    // Target expressed in the reference link: p* = p_ref + R_ref t, R* = R_ref T; the error's
    // Jacobian subtracts the motion of p* as a point of the reference link.
    const Eigen::Matrix3d& Rr = d.link_rotation[static_cast<std::size_t>(reference_link_)];
    const Eigen::Vector3d& pr = d.link_position[static_cast<std::size_t>(reference_link_)];
    target_p = pr + Rr * target_position_;
    target_R = Rr * target_rotation_;
    ff.head<3>() = Rr * target_velocity_.head<3>();
    ff.tail<3>() = Rr * target_velocity_.tail<3>();
    model::linkJacobian(*c.model, d, reference_link_, reference_full_);
    shiftToPoint(reference_full_, target_p - pr);
    full_ -= reference_full_;
  }
  Eigen::Matrix<double, 6, 1> e;
  e.head<3>() = position_ - target_p;
  e.tail<3>() = rotationLog(rotation_ * target_R.transpose());
  int k = 0;
  for (int a = 0; a < 6; ++a) {
    if (!axes_[static_cast<std::size_t>(a)]) continue;
    error_[k] = e[a];
    jacobian_.row(k) = full_.row(a);
    reference_[k] = ff[a] - gain_ * e[a];
    ++k;
  }
}

CenterOfMassTask::CenterOfMassTask(std::string name, const model::Model& model,
                                   std::array<bool, 3> axes, double gain)
    : Task(std::move(name), (axes[0] ? 1 : 0) + (axes[1] ? 1 : 0) + (axes[2] ? 1 : 0), model.nv,
           gain),
      axes_(axes),
      full_(Eigen::MatrixXd::Zero(3, model.nv)) {}

void CenterOfMassTask::setTarget(const Eigen::Vector3d& position, const Eigen::Vector3d& velocity) {
  target_ = position;
  velocity_ = velocity;
}

void CenterOfMassTask::update(const TaskContext& c) noexcept {
  com_ = model::centerOfMass(*c.model, *c.kinematics);
  model::centerOfMassJacobian(*c.model, *c.kinematics, full_);
  int k = 0;
  for (int a = 0; a < 3; ++a) {
    if (!axes_[static_cast<std::size_t>(a)]) continue;
    error_[k] = com_[a] - target_[a];
    jacobian_.row(k) = full_.row(a);
    reference_[k] = velocity_[a] - gain_ * error_[k];
    ++k;
  }
}

PostureTask::PostureTask(std::string name, const model::Model& model, std::vector<int> joints,
                         double gain, Eigen::VectorXd target)
    : Task(std::move(name),
           joints.empty() ? model.nv - (model.floating_base ? 6 : 0)
                          : static_cast<int>(joints.size()),
           model.nv, gain),
      columns_(std::move(joints)),
      target_(std::move(target)),
      tangent_(Eigen::VectorXd::Zero(model.nv)) {
  if (columns_.empty())
    for (int v = model.floating_base ? 6 : 0; v < model.nv; ++v)
      columns_.push_back(v);
  for (std::size_t k = 0; k < columns_.size(); ++k)
    jacobian_(static_cast<Eigen::Index>(k), columns_[k]) = 1.0;
}

void PostureTask::update(const TaskContext& c) noexcept {
  model::difference(*c.model, target_, *c.q, tangent_);
  for (std::size_t k = 0; k < columns_.size(); ++k) {
    const auto row = static_cast<Eigen::Index>(k);
    error_[row] = tangent_[columns_[k]];
    reference_[row] = -gain_ * error_[row];
  }
}

GazeTask::GazeTask(std::string name, const model::Model& model, int link, Eigen::Vector3d axis,
                   double gain)
    : Task(std::move(name), 2, model.nv, gain),
      link_(link),
      axis_(axis.normalized()),
      full_(Eigen::MatrixXd::Zero(6, model.nv)),
      direction_jacobian_(Eigen::MatrixXd::Zero(3, model.nv)) {
  basis_.col(0) = axis_.unitOrthogonal();
  basis_.col(1) = axis_.cross(basis_.col(0));
}

void GazeTask::update(const TaskContext& c) noexcept {
  const model::Data& d = *c.kinematics;
  const Eigen::Matrix3d& R = d.link_rotation[static_cast<std::size_t>(link_)];
  const Eigen::Vector3d to_target = target_ - d.link_position[static_cast<std::size_t>(link_)];
  const double distance = std::max(to_target.norm(), 1e-6);
  const Eigen::Vector3d u = to_target / distance;
  const Eigen::Vector3d ul = R.transpose() * u;  // the target's direction in the link frame
  // e = θ/sin θ · Bᵀ(a × u_L): the rotation that brings the axis onto the target, in the plane
  // normal to the axis (the image plane of the paper's camera), of norm θ. Rank 2 everywhere
  // but θ = π (the target right behind, which it repels); the form a − u had a third row of
  // singular value ∝ θ, damped at every cycle of a converging gaze.
  const Eigen::Vector3d cross = axis_.cross(ul);
  const double sine = cross.norm();
  const double angle = std::atan2(sine, axis_.dot(ul));
  constexpr double kSmallAngle = 1e-6;  // below: θ/sin θ = 1 and its derivative 0 to 1e-13
  const bool small = angle < kSmallAngle;
  const double gain = small ? 1.0 : angle / std::max(sine, 1e-9);
  const double gain_rate = small ? 0.0 : (sine - angle * axis_.dot(ul)) / (sine * sine);
  const Eigen::Vector2d projected = basis_.transpose() * cross;
  // u̇_L = Rᵀ u̇ + u_L × ω_L with u̇ = −(I − uuᵀ) ṗ / |t − p| and ω_L = Rᵀ ω;
  // ė = (g Bᵀ[a]× − (g'/sin θ) Bᵀ(a × u_L) aᵀ) u̇_L, since θ̇ = −aᵀu̇_L / sin θ.
  model::linkJacobian(*c.model, d, link_, full_);
  const Eigen::Matrix3d Pu =
      -R.transpose() * (Eigen::Matrix3d::Identity() - u * u.transpose()) / distance;
  const Eigen::Matrix3d Su = skew(ul) * R.transpose();
  for (int col = 0; col < full_.cols(); ++col)
    direction_jacobian_.col(col) = Pu * full_.block<3, 1>(0, col) + Su * full_.block<3, 1>(3, col);
  Eigen::Matrix<double, 2, 3> E = gain * basis_.transpose() * skew(axis_);
  if (!small) E -= (gain_rate / std::max(sine, 1e-9)) * projected * axis_.transpose();
  jacobian_.noalias() = E * direction_jacobian_;
  error_ = gain * projected;
  reference_ = -gain_ * error_;
}

JointLimitTask::JointLimitTask(std::string name, const model::Model& model, double kappa,
                               double margin, double max_acceleration)
    : Task(std::move(name), 1, model.nv, kappa),
      max_acceleration_(max_acceleration),
      row_(1, 1),
      gradient_(Eigen::VectorXd::Zero(model.nv)),
      direction_(Eigen::VectorXd::Zero(model.nv)) {
  for (const model::Joint& j : model.joints) {
    if (j.v_index < 0 || j.type == model::JointType::Floating) continue;
    if (!std::isfinite(j.lower) || !std::isfinite(j.upper) || !(j.upper > j.lower)) continue;
    const double range = j.upper - j.lower;
    bounds_.push_back(
        {j.q_index, j.v_index, j.lower + margin * range, j.upper - margin * range, range});
  }
}

void JointLimitTask::update(const TaskContext& c) noexcept {
  // Eq. 12-13: V = ½ Σ α²/Δq, ∂V/∂q_i = α_i/Δq_i; eq. 9-11 ask q̇ = −κ∇V, i.e. n·q̇ = −κ‖∇V‖.
  potential_ = 0.0;
  active_ = 0;
  gradient_.setZero();
  for (const Bound& b : bounds_) {
    const double q = (*c.q)[b.q];
    const double alpha = q < b.lower ? q - b.lower : (q > b.upper ? q - b.upper : 0.0);
    if (alpha == 0.0) continue;
    ++active_;
    potential_ += 0.5 * alpha * alpha / b.range;
    gradient_[b.v] = alpha / b.range;
  }
  const double norm = gradient_.norm();
  jacobian_.setZero();
  reference_[0] = 0.0;
  error_[0] = potential_;
  // On while some joint is past its threshold; released once all are back inside and the dwell
  // has passed. Until then the row keeps its last direction with a zero regulation: dropping it
  // at the threshold would hand that direction to the levels below in one step.
  if (!row_.update(0, active_ > 0, active_ == 0, c.time)) {
    had_row_ = false;
    return;
  }
  // The joints' velocity along the row's direction before it turns (for the re-basing below).
  const bool rebase = had_row_ && c.previous_command != nullptr;
  const double along_before = rebase ? direction_.dot(*c.previous_command) : 0.0;
  if (norm > 0.0) {
    // The direction blend near ∇V = 0 (class comment). A kept direction that no longer descends
    // V (the active set changed sign) gives way to the fresh one.
    const double beta = std::min(1.0, norm / kDirectionBlendGradient);
    if (beta >= 1.0 || !had_row_ || direction_.dot(gradient_) <= 0.0) {
      direction_ = gradient_ / norm;
    } else {
      direction_ = (1.0 - beta) * direction_ + (beta / norm) * gradient_;
      direction_.normalize();
    }
  }
  had_row_ = true;
  jacobian_.row(0) = direction_.transpose();
  const double regulation = -gain_ * norm;
  const double velocity = c.previous_command ? direction_.dot(*c.previous_command) : 0.0;
  const bool kept = row_.used(0);
  row_.assign(0, velocity, regulation);
  // A row that turned (a joint entered or left ∇V) continues from the joints' velocity along
  // its new direction, which its braking then relaxes: held at the old one, the row stopped the
  // joint that entered within a few cycles (the humanoid's walk: the stance hip pitch, entering
  // at 0.6 rad/s, braked to 0.19 in four cycles, steps of 0.14 rad/s).
  if (rebase && kept) row_.rebase(0, velocity - along_before);
  const double rate = ConstraintRows::brakingRate(direction_, max_acceleration_, c.level_singular);
  // No stopping share: a joint-limit row has no floor of its own (the joints stop at the limits).
  reference_[0] = row_.reference(0, regulation, rate, c.dt,
                                 ConstraintRows::keptRate(c.level_singular, rate, 0.0));
}

}  // namespace clearance::control
