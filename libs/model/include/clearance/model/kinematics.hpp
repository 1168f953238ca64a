#pragma once
// Kinematics as free functions over (Model, Data). None of them allocates or throws once Data
// is built; sizes are the caller's contract (checkConfiguration() validates untrusted input).
//
// Frames: every output is in the world frame. Jacobians are over the velocity vector v (size
// nv, floating base included, DESIGN.md conventions), with world-aligned axes; 6-row Jacobians
// have the linear rows first, taken at the point named.

#include <Eigen/Core>
#include <string>

#include "clearance/model/data.hpp"
#include "clearance/model/model.hpp"

namespace clearance::model {

/// Throws ModelError when `q` has the wrong size, a non-finite entry, or a free-flyer quaternion
/// farther than `quaternion_tolerance` from unit norm. `what` names the source in the message.
void checkConfiguration(const Model& model, const Eigen::VectorXd& q, const std::string& what,
                        double quaternion_tolerance = 1e-6);
/// Same for a velocity vector (size nv, finite).
void checkVelocity(const Model& model, const Eigen::VectorXd& v, const std::string& what);

/// Computes every link pose and every joint axis in the world for configuration q (size nq).
void forwardKinematics(const Model& model, Data& data,
                       const Eigen::Ref<const Eigen::VectorXd>& q) noexcept;

/// The 6 x nv Jacobian of link `link`'s frame at its origin (after forwardKinematics):
/// [linear velocity of the origin; angular velocity], world-aligned. J must be 6 x nv.
void linkJacobian(const Model& model, const Data& data, int link,
                  Eigen::Ref<Eigen::MatrixXd> J) noexcept;

/// The 3 x nv Jacobian of a point fixed in link `link`, given by its world position p (after
/// forwardKinematics): dp/dt = J v. It is METHOD.md eq. 2-3 (x J1 + y J2 + z J3 + J4), computed as
/// J_v - [p - T]x J_w. J must be 3 x nv.
void pointJacobian(const Model& model, const Data& data, int link, const Eigen::Vector3d& p,
                   Eigen::Ref<Eigen::MatrixXd> J) noexcept;

/// Adds `weight` times the point Jacobian above to J (for sums over points, e.g. CoM, and for
/// the difference of two witness points' Jacobians in the distance gradient).
void addPointJacobian(const Model& model, const Data& data, int link, const Eigen::Vector3d& p,
                      double weight, Eigen::Ref<Eigen::MatrixXd> J) noexcept;

/// Row vector (1 x nv) n^T J_p for a point p fixed in `link`, accumulated with `weight` into g:
/// g += weight * n^T J_p. This is the building block of the distance gradient (METHOD.md eq. 1)
/// and costs one pass over the link's supporting joints.
void addProjectedPointJacobian(const Model& model, const Data& data, int link,
                               const Eigen::Vector3d& p, const Eigen::Vector3d& n, double weight,
                               Eigen::Ref<Eigen::VectorXd> g) noexcept;

/// Centre of mass in the world (after forwardKinematics). Zero when the model has no mass.
Eigen::Vector3d centerOfMass(const Model& model, const Data& data) noexcept;

/// The 3 x nv Jacobian of the centre of mass. J must be 3 x nv.
void centerOfMassJacobian(const Model& model, const Data& data,
                          Eigen::Ref<Eigen::MatrixXd> J) noexcept;

/// q_next = q ⊕ v·dt: joints add, the free-flyer moves on SE(3) by the exponential map of its
/// base-frame twist (Pinocchio's integrate). q_next may alias q.
void integrate(const Model& model, const Eigen::Ref<const Eigen::VectorXd>& q,
               const Eigen::Ref<const Eigen::VectorXd>& v, double dt,
               Eigen::Ref<Eigen::VectorXd> q_next) noexcept;

/// The tangent vector v (size nv) with integrate(q0, v, 1) == q1: q1 ⊖ q0. Joints subtract; the
/// free-flyer takes SE(3)'s logarithm of T0⁻¹ T1 (a base-frame twist, Pinocchio's difference).
/// Posture errors and the controller's first-order correction of old proximity frames use it.
void difference(const Model& model, const Eigen::Ref<const Eigen::VectorXd>& q0,
                const Eigen::Ref<const Eigen::VectorXd>& q1,
                Eigen::Ref<Eigen::VectorXd> v) noexcept;

/// A uniformly random configuration within the joint limits (continuous joints in [-pi, pi], the
/// free-flyer at a random pose in a 1 m cube with a random orientation), from `seed`.
Eigen::VectorXd randomConfiguration(const Model& model, unsigned seed);

}  // namespace clearance::model
