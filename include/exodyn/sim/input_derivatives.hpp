// exodyn — directional derivatives of the generalized forces and powers of the joint motors
// (docs/model.md §12, T1) and of the external forces (X1), for the forward sensitivities of a
// run (sensitivity.hpp, docs/simulation.md §8.1).
//
// Both depend on q through the link frames: Q_m = (∂θ/∂q)ᵀ τ(t, θ(q), θ̇(q, q̇)) and
// Q_e = J_point(q)ᵀ F(t). Their derivatives along a direction (δq, δq̇) are taken by
// forward-mode differentiation, a dual number a + b ε through the templated Scalar of the
// very functions the run evaluates (computeFrames, computeJointFrames, jointRatesFromFrames,
// jointMotorForcesFromFrames, addPointForce, pointVelocity; Torque::value), so that each rule
// is written once and the derivative is exact. An external force's components are inputs of
// t alone (a number, a sine, a table): F has no q-dependence of its own.
//
// Allocation-free after construction (the dual's derivative part has a fixed size of 1).
#pragma once

#include <Eigen/Core>
// After Eigen/Core: the AutoDiff module needs it first.
#include <unsupported/Eigen/AutoDiff>

#include <cstddef>

#include "exodyn/external_force.hpp"
#include "exodyn/joints.hpp"
#include "exodyn/kinematics.hpp"
#include "exodyn/sim/system.hpp"

namespace exodyn {
namespace sim {

/// The derivatives of the joint motors' and external forces' generalized forces and of their
/// actuators' powers along one direction at a time, at the state of a SimulationSystem.
class JointInputDerivatives {
 public:
  /// a + b ε: value and the derivative along the current direction.
  using Dual = Eigen::AutoDiffScalar<Eigen::Matrix<double, 1, 1>>;
  using DualVector = Eigen::Matrix<Dual, Eigen::Dynamic, 1>;

  explicit JointInputDerivatives(const SimulationSystem& sys)
      : sys_(sys),
        model_(sys.model().template cast<Dual>()),
        joints_(sys.joints().template cast<Dual>()),
        data_(model_),
        jdata_(model_) {
    const int nq = sys.model().nq(), n = sys.model().nlinks();
    const Eigen::Index ne = static_cast<Eigen::Index>(sys.externalForces().size());
    q_.resize(nq);
    qd_.resize(nq);
    Qe_.resize(nq);
    tau_.resize(2, n);
    dQ_.setZero(nq);
    tau_value_.setZero(2, n);
    tau_deriv_.setZero(2, n);
    rate_value_.setZero(2, n);
    rate_deriv_.setZero(2, n);
    force_.setZero(3, ne);
    velocity_deriv_.setZero(3, ne);
  }

  /// The system has joint motors or external forces (else there is nothing to differentiate).
  bool active() const { return sys_.hasMotors() || !sys_.externalForces().empty(); }

  /// Along (δq, δq̇) (full coordinates, 3n each) at t and the system's (q, q̇) (after its
  /// rhs or powersAt at t): δQ of the motors and forces into dQ(), and the values and
  /// derivatives of each motor's τ and θ̇ and of each force point's velocity. `direct`, if
  /// motor_link ≥ 0: the derivative of that motor's τ with respect to the parameter at fixed
  /// (θ, θ̇) (a field of its signal, a PD gain), added to δτ.
  template <typename DQ, typename DQD>
  void evaluate(double t, const Eigen::MatrixBase<DQ>& dq, const Eigen::MatrixBase<DQD>& dqd, int motor_link = -1,
                int motor_axis = 0, double direct = 0.0) {
    const int nq = sys_.model().nq(), n = sys_.model().nlinks();
    for (int k = 0; k < nq; ++k) {
      q_[k] = Dual(sys_.q()[k], Eigen::Matrix<double, 1, 1>(dq[k]));
      qd_[k] = Dual(sys_.qd()[k], Eigen::Matrix<double, 1, 1>(dqd[k]));
    }
    dQ_.setZero();
    computeFrames(model_, data_, q_);
    if (sys_.hasMotors()) {
      computeJointFrames(model_, joints_, data_, jdata_);      // A1
      jointRatesFromFrames(model_, joints_, data_, jdata_, qd_);  // A2
      for (int i = 0; i < n; ++i)
        for (int k = 0; k < 2; ++k) {
          tau_(k, i) = sys_.motorUsed(i, k) ? sys_.inputs()[static_cast<std::size_t>(i)].joint_motor[k].value(
                                                  t, jdata_.theta(k, i), jdata_.theta_dot(k, i))
                                            : Dual(0.0);
          if (i == motor_link && k == motor_axis) tau_(k, i).derivatives()[0] += direct;
          tau_value_(k, i) = tau_(k, i).value();
          tau_deriv_(k, i) = tau_(k, i).derivatives()[0];
          rate_value_(k, i) = jdata_.theta_dot(k, i).value();
          rate_deriv_(k, i) = jdata_.theta_dot(k, i).derivatives()[0];
        }
      const auto& Qm = jointMotorForcesFromFrames(model_, joints_, data_, jdata_, tau_);  // T1
      for (int r = 0; r < nq; ++r) dQ_[r] += Qm[r].derivatives()[0];
    }
    const std::vector<ExternalForce>& ext = sys_.externalForces();
    if (ext.empty()) return;
    for (int r = 0; r < nq; ++r) Qe_[r] = Dual(0.0);
    for (std::size_t e = 0; e < ext.size(); ++e) {
      const ExternalForce& f = ext[e];
      const Eigen::Index c = static_cast<Eigen::Index>(e);
      for (int k = 0; k < 3; ++k) force_(k, c) = f.force[k].value(t);  // in f.frame
      const Eigen::Vector3d Fw = f.frame * force_.col(c);
      const Eigen::Matrix<Dual, 3, 1> Fd = Fw.cast<Dual>();
      addPointForce(model_, data_, f.link, Dual(f.at), Fd, Qe_);  // X1
      const Eigen::Matrix<Dual, 3, 1> v = pointVelocity(model_, data_, f.link, Dual(f.at), qd_);
      for (int k = 0; k < 3; ++k) {
        Dual vk(0.0);
        for (int l = 0; l < 3; ++l) vk += f.frame(l, k) * v[l];  // frameᵀ v: the components' velocities
        velocity_deriv_(k, c) = vk.derivatives()[0];
      }
    }
    for (int r = 0; r < nq; ++r) dQ_[r] += Qe_[r].derivatives()[0];
  }

  /// δQ of the last evaluate (3n; 0 on the rows nothing reaches).
  const Eigen::VectorXd& dQ() const { return dQ_; }

  /// δP of actuator `a` of the system's actuators() (a joint motor: P = τ θ̇; an external
  /// force's component c: P = F_c v_c), for the last evaluate; 0 for the other kinds.
  double powerDerivative(const Actuator& a) const {
    if (a.kind == Actuator::Kind::JointMotor)
      return tau_deriv_(a.axis, a.link) * rate_value_(a.axis, a.link) +
             tau_value_(a.axis, a.link) * rate_deriv_(a.axis, a.link);
    if (a.kind == Actuator::Kind::ExternalForce) return force_(a.axis, a.source) * velocity_deriv_(a.axis, a.source);
    return 0.0;
  }

 private:
  const SimulationSystem& sys_;
  ModelTpl<Dual> model_;
  JointsTpl<Dual> joints_;
  DataTpl<Dual> data_;
  JointDataTpl<Dual> jdata_;
  DualVector q_, qd_, Qe_;
  Eigen::Matrix<Dual, 2, Eigen::Dynamic> tau_;
  Eigen::VectorXd dQ_;
  Eigen::Matrix2Xd tau_value_, tau_deriv_, rate_value_, rate_deriv_;
  Eigen::Matrix3Xd force_, velocity_deriv_;
};

}  // namespace sim
}  // namespace exodyn
