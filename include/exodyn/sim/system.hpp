// exodyn — the system a simulation integrates: the model under its inputs, reduced to the
// free coordinates when some lengths are prescribed (docs/simulation.md §1–§3).
//
// Eigen only (no SUNDIALS): the right-hand side, the actuator forces and powers, and the
// energies. Allocation-free after construction.
#pragma once

#include <Eigen/Cholesky>
#include <Eigen/Core>

#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "exodyn/dynamics.hpp"
#include "exodyn/energy.hpp"
#include "exodyn/external_force.hpp"
#include "exodyn/joints.hpp"
#include "exodyn/kinematics.hpp"
#include "exodyn/mass_solve.hpp"
#include "exodyn/inputs.hpp"
#include "exodyn/model.hpp"
#include "exodyn/rules/axial.hpp"
#include "exodyn/names.hpp"
#include "exodyn/sim/constrained.hpp"
#include "exodyn/sim/options.hpp"

namespace exodyn {
namespace sim {

/// One source of work on the system: a torque on an angle, an axial force on an elastic
/// length, the actuator that imposes a prescribed length, a joint motor on one axis of a
/// link's joint, or one world component of an external force.
struct Actuator {
  enum class Kind { TorquePhi, TorquePsi, AxialForce, PrescribedLength, JointMotor, ExternalForce };
  Kind kind;
  int link;          ///< 0-based
  int coordinate;    ///< index in q (-1 for joint motors and external forces)
  std::string name;  ///< column name: M_phi_2, M_psi_2, Fa_2, F_2, tau1_2, tau2_2 (links from
                     ///< 1), Fx_ext_1, Fy_ext_1, Fz_ext_1 (external forces from 1)
  int axis = 0;      ///< JointMotor: the joint axis (0, 1); ExternalForce: the component (0..2)
  int source = -1;   ///< ExternalForce: its index in the external forces
};

class SimulationSystem {
 public:
  using Vector = Eigen::VectorXd;
  using Matrix = Eigen::MatrixXd;

  /// `inputs` has one entry per link; `joints` one joint per link (empty: every joint the
  /// default azimuthElevation(), docs/model.md §12); `external` the external forces. Throws
  /// std::invalid_argument on a size mismatch or a force on a link that does not exist.
  SimulationSystem(const Model& model, std::vector<LinkInputs> inputs, Joints joints = Joints(),
                   std::vector<ExternalForce> external = {})
      : model_(withoutPrescribedSprings(model, inputs)),
        inputs_(std::move(inputs)),
        data_(model_),
        joints_given_(joints.size() != 0),
        joints_(joints.size() == 0 ? Joints(model_) : std::move(joints)),
        jdata_(model_),
        external_(std::move(external)) {
    const int n = model_.nlinks();
    if (static_cast<int>(inputs_.size()) != n)
      throw std::invalid_argument("inputs: expected one entry per link (" + std::to_string(n) +
                                  "), found " + std::to_string(inputs_.size()));
    if (joints_.size() != n)
      throw std::invalid_argument("joints: expected one joint per link (" + std::to_string(n) +
                                  "), found " + std::to_string(joints_.size()));
    for (const ExternalForce& f : external_)
      if (f.link < 0 || f.link >= n || !(f.at >= 0.0 && f.at <= 1.0))
        throw std::invalid_argument("external force: the link must exist and 'at' be in [0, 1]");
    free_ = sim::freeCoordinates(model_, inputs_);
    for (int i = 0; i < n; ++i)
      if (prescribed(i)) prescribed_.push_back(i);
    for (int i = 0; i < n; ++i) has_prescribed_ = has_prescribed_ || (prescribed(i) && !rigid(i));
    constrained_ = ConstrainedDynamics(model_, prescribedFlags(inputs_));
    // Actuators in link order: torques, then the axial force or the length actuator.
    for (int i = 0; i < n; ++i) {
      const LinkInputs& in = inputs_[static_cast<std::size_t>(i)];
      if (!in.torque_phi.isZero())
        actuators_.push_back({Actuator::Kind::TorquePhi, i, model_.idxPhi(i), torqueName(Coordinate::Phi, i)});
      if (!in.torque_psi.isZero())
        actuators_.push_back({Actuator::Kind::TorquePsi, i, model_.idxPsi(i), torqueName(Coordinate::Psi, i)});
      if (prescribed(i))
        actuators_.push_back({Actuator::Kind::PrescribedLength, i, model_.idxLength(i), lengthForceName(i)});
      else if (!in.axial_force.isZero())
        actuators_.push_back({Actuator::Kind::AxialForce, i, model_.idxLength(i), axialForceName(i)});
    }
    // Then the joint motors, in link and axis order (a hinge has one), then the external
    // forces' components.
    for (int i = 0; i < n; ++i)
      for (int k = 0; k < 2; ++k) {
        if (!motorUsed(i, k)) continue;
        actuators_.push_back({Actuator::Kind::JointMotor, i, -1, jointMotorName(k, i), k});
        has_motors_ = true;
      }
    for (std::size_t e = 0; e < external_.size(); ++e)
      for (int c = 0; c < 3; ++c)
        if (!external_[e].force[c].isZero())
          actuators_.push_back({Actuator::Kind::ExternalForce, external_[e].link, -1,
                                externalForceName(c, static_cast<int>(e)), c, static_cast<int>(e)});
    tau_.setZero(2, n);
    ext_force_.setZero(3, static_cast<Eigen::Index>(external_.size()));
    ext_velocity_.setZero(3, static_cast<Eigen::Index>(external_.size()));
    const int nq = model_.nq(), nf = nfree();
    q_.setZero(nq);
    qd_.setZero(nq);
    qdd_.setZero(nq);
    Q_.setZero(nq);
    Q_inputs_.setZero(nq);
    rhs_f_.setZero(nf);
    // Sets the factor's info(): assigning an LLT copies it (UBSan). M_ff and its factor are
    // sized on the first dense right-hand side only, so that large models stay O(n) in
    // memory and setup (docs/simulation.md §5.4).
    llt_.compute(Matrix::Identity(1, 1));
    link_force_.setZero(n);
    prescribed_force_.setZero(static_cast<Eigen::Index>(prescribed_.size()));
    // Rigid links do no work (l̇ = 0): their actuators F_i need no quadrature.
    for (const Actuator& a : actuators_) has_work_ = has_work_ || !(a.kind == Actuator::Kind::PrescribedLength && rigid(a.link));
    for (int i = 0; i < n; ++i) has_work_ = has_work_ || model_.link(i).damping != 0.0;
    power_.setZero(static_cast<Eigen::Index>(actuators_.size()));
    force_.setZero(static_cast<Eigen::Index>(actuators_.size()));
  }

  /// The model actually integrated: prescribed links have their spring and damper removed.
  const Model& model() const { return model_; }
  const std::vector<LinkInputs>& inputs() const { return inputs_; }
  /// Link i's length is imposed: prescribed or rigid (docs/simulation.md §2.1).
  bool prescribed(int i) const { return lengthImposed(inputs_[static_cast<std::size_t>(i)].length_mode); }
  bool rigid(int i) const { return inputs_[static_cast<std::size_t>(i)].length_mode == LengthMode::Rigid; }
  /// Indices into q of the free coordinates, in state order (angles, then elastic lengths).
  const std::vector<int>& freeCoordinates() const { return free_; }
  /// The links whose length is imposed (prescribed or rigid), in link order.
  const std::vector<int>& prescribedLinks() const { return prescribed_; }
  /// Whether powersAt() evaluates the right-hand side: a prescribed (not rigid) length's
  /// force does work.
  bool powersNeedRhs() const { return has_prescribed_; }
  const std::vector<Actuator>& actuators() const { return actuators_; }
  int nfree() const { return static_cast<int>(free_.size()); }
  /// State y = [q_f; q̇_f].
  int nstate() const { return 2 * nfree(); }

  /// The state of the full coordinates (q, q̇): the free part of both.
  void packState(const Vector& q, const Vector& qd, double* y) const {
    const int nf = nfree();
    for (int k = 0; k < nf; ++k) {
      y[k] = q[free_[static_cast<std::size_t>(k)]];
      y[nf + k] = qd[free_[static_cast<std::size_t>(k)]];
    }
  }

  /// Full q, q̇ and the prescribed q̈ at time t from the state (into q(), qd(), qdd()).
  void expand(double t, const double* y) {
    evaluated_ = false;
    const int nf = nfree();
    for (int k = 0; k < nf; ++k) {
      q_[free_[static_cast<std::size_t>(k)]] = y[k];
      qd_[free_[static_cast<std::size_t>(k)]] = y[nf + k];
    }
    for (int i : prescribed_) {
      double dl = 0, dld = 0, dldd = 0;
      if (!rigid(i)) inputs_[static_cast<std::size_t>(i)].delta_length.eval(t, dl, dld, dldd);
      const int r = model_.idxLength(i);
      q_[r] = model_.link(i).rest_length + dl;
      qd_[r] = dld;
      qdd_[r] = dldd;
    }
  }

  /// Right-hand side ẏ = [q̇_f; q̈_f] with M_ff q̈_f = Q_f − h_f − M_fp q̈_p (docs/simulation.md
  /// §3), by the O(n) path (or the dense one, see useDense). Leaves q, q̇, q̈, Q in place for
  /// the outputs. Returns false when the mass matrix is not positive definite (a coordinate
  /// singularity) — the caller treats that as recoverable.
  bool rhs(double t, const double* y, double* ydot) {
    expand(t, y);
    generalizedForces(t);
    last_dense_ = dense_ || !rhsRecursive();
    const bool ok = !last_dense_ || rhsDense();
    if (!ok) return false;
    evaluated_ = true;
    rod_accelerations_ = !last_dense_;
    last_t_ = t;
    const int nf = nfree();
    for (int k = 0; k < nf; ++k) {
      const int r = free_[static_cast<std::size_t>(k)];
      ydot[k] = qd_[r];
      ydot[nf + k] = qdd_[r];
    }
    return true;
  }

  /// Whether the last evaluation of the system was a successful rhs() at exactly (t, y), so
  /// that its frames and its factor of M_ff are those of (t, y) (solveFactored may use
  /// them). Any later expand() (the margins, powersAt without prescribed lengths) clears it.
  bool evaluatedAt(double t, const double* y) const {
    if (!evaluated_ || t != last_t_) return false;
    const int nf = nfree();
    for (int k = 0; k < nf; ++k)
      if (y[k] != q_[free_[static_cast<std::size_t>(k)]] || y[nf + k] != qd_[free_[static_cast<std::size_t>(k)]])
        return false;
    return true;
  }

  /// Whether data() holds, from the last successful rhs() on the O(n) path, the frames, α
  /// and the rod accelerations a_i = J_i q̈_i + α_i in data().fd_sol (until solveFactored
  /// or another evaluation overwrites them).
  bool rodAccelerationsInData() const { return evaluated_ && !last_dense_ && rod_accelerations_; }

  /// With the factor of the last successful rhs() (evaluatedAt its state): x with
  /// M_ff x_f = b_f − M_fp x_p on the free rows and x_p = xdd_imposed on the imposed rows (b,
  /// x and xdd_imposed full 3n vectors; x_p read from xdd_imposed's imposed rows), and the
  /// residual of each imposed row, force[a] = (M x − b)_{l_p} for prescribedLinks()[a] — the
  /// linear solve of the right-hand side (§3.1) with its bias removed, O(n) on the recursive
  /// path, by the dense Cholesky when the last rhs() took the dense one. For the forward
  /// sensitivities (sensitivity.hpp): one such solve per direction. Allocation-free;
  /// overwrites data().fd_rhs and data().fd_sol.
  void solveFactored(const Vector& b, const Vector& xdd_imposed, Vector& x, Vector& force) {
    rod_accelerations_ = false;
    if (last_dense_) {
      const int nf = nfree();
      for (int a = 0; a < nf; ++a) {
        const int ra = free_[static_cast<std::size_t>(a)];
        double r = b[ra];
        for (int i : prescribed_) r -= data_.M(ra, model_.idxLength(i)) * xdd_imposed[model_.idxLength(i)];
        rhs_f_[a] = r;
      }
      llt_.solveInPlace(rhs_f_);
      for (int i : prescribed_) x[model_.idxLength(i)] = xdd_imposed[model_.idxLength(i)];
      for (int k = 0; k < nf; ++k) x[free_[static_cast<std::size_t>(k)]] = rhs_f_[k];
      for (std::size_t a = 0; a < prescribed_.size(); ++a) {
        const int r = model_.idxLength(prescribed_[a]);
        force[static_cast<Eigen::Index>(a)] = data_.M.row(r).dot(x) - b[r];
      }
      return;
    }
    if (prescribed_.empty()) {
      solveMass(model_, data_, b, x);  // O3 with forwardDynamicsRecursive's factor
      return;
    }
    constrained_.solveFactored(model_, data_, b, xdd_imposed, x, link_force_);
    for (std::size_t a = 0; a < prescribed_.size(); ++a)
      force[static_cast<Eigen::Index>(a)] = link_force_[prescribed_[a]];
  }

  /// Use the dense Cholesky of M_ff instead of the O(n) path (for tests and comparisons).
  /// Sizes the dense workspace here, so that the dense right-hand side allocates nothing.
  void useDense(bool dense) {
    dense_ = dense;
    if (dense) sizeDense();
  }

 private:
  /// O(n) (docs/simulation.md §3.1): forwardDynamicsRecursive, or with imposed lengths the
  /// constrained elimination of sim/constrained.hpp, which also gives their forces F_p.
  bool rhsRecursive() {
    if (prescribed_.empty()) {
      forwardDynamicsRecursive(model_, data_, q_, qd_, Q_);
      if (data_.mass_factor_info != Eigen::Success) return false;
      for (int r : free_) qdd_[r] = data_.qdd[r];
      return true;
    }
    if (!constrained_.forward(model_, data_, q_, qd_, Q_, qdd_, link_force_)) return false;
    for (int r : free_) qdd_[r] = data_.qdd[r];
    for (std::size_t a = 0; a < prescribed_.size(); ++a)
      prescribed_force_[static_cast<Eigen::Index>(a)] = link_force_[prescribed_[a]];
    return true;
  }

  /// M_ff and its Cholesky at their size (on the first dense use only: O(n²) memory).
  void sizeDense() {
    const int nf = nfree();
    if (Mff_.rows() == nf) return;
    Mff_.setZero(nf, nf);
    llt_.compute(Matrix::Identity(nf, nf));
  }

  /// Dense: M_ff q̈_f = Q_f − h_f − M_fp q̈_p by Cholesky; F_p = (M q̈ + h)_{l_p}.
  bool rhsDense() {
    massMatrix(model_, data_, q_);
    bias(model_, data_, q_, qd_);
    const int nf = nfree();
    sizeDense();
    for (int a = 0; a < nf; ++a) {
      const int ra = free_[static_cast<std::size_t>(a)];
      double r = Q_[ra] - data_.h[ra];
      for (int i : prescribed_) r -= data_.M(ra, model_.idxLength(i)) * qdd_[model_.idxLength(i)];
      rhs_f_[a] = r;
      for (int b = 0; b < nf; ++b) Mff_(a, b) = data_.M(ra, free_[static_cast<std::size_t>(b)]);
    }
    llt_.compute(Mff_);
    if (llt_.info() != Eigen::Success) return false;
    llt_.solveInPlace(rhs_f_);
    for (int k = 0; k < nf; ++k) qdd_[free_[static_cast<std::size_t>(k)]] = rhs_f_[k];
    for (std::size_t a = 0; a < prescribed_.size(); ++a) {
      const int r = model_.idxLength(prescribed_[a]);
      // Beyond what the inputs already apply to l_p (an external force's share).
      prescribed_force_[static_cast<Eigen::Index>(a)] = data_.M.row(r).dot(qdd_) + data_.h[r] - Q_[r];
    }
    return true;
  }

 public:

  /// After rhs(): the actuators' forces (data for the CSV) and powers Q_a q̇_a. The force
  /// of a prescribed length is F_i = (M q̈ + h)_{l_i}, the link's spring and damper being
  /// absent from model() (docs/simulation.md §3.2).
  void actuatorOutputs() {
    for (std::size_t a = 0; a < actuators_.size(); ++a) {
      const Actuator& act = actuators_[a];
      if (act.kind == Actuator::Kind::JointMotor) {
        const double tau = tau_(act.axis, act.link);
        force_[static_cast<Eigen::Index>(a)] = tau;
        power_[static_cast<Eigen::Index>(a)] = tau * jdata_.theta_dot(act.axis, act.link);  // τ θ̇
        continue;
      }
      if (act.kind == Actuator::Kind::ExternalForce) {
        const double F = ext_force_(act.axis, act.source);
        force_[static_cast<Eigen::Index>(a)] = F;
        power_[static_cast<Eigen::Index>(a)] = F * ext_velocity_(act.axis, act.source);  // F_c v_c
        continue;
      }
      // Only the actuator's own input: Q_ also holds the joint motors' and external forces'
      // generalized forces, whose power is counted by their own actuators.
      double f = Q_inputs_[act.coordinate];
      if (act.kind == Actuator::Kind::PrescribedLength)
        for (std::size_t p = 0; p < prescribed_.size(); ++p)
          if (prescribed_[p] == act.link) f = prescribed_force_[static_cast<Eigen::Index>(p)];
      force_[static_cast<Eigen::Index>(a)] = f;
      power_[static_cast<Eigen::Index>(a)] = f * qd_[act.coordinate];
    }
  }

  /// The actuator powers (and forces) at (t, y) for the work integrals: the full right-hand
  /// side is needed only for the forces of prescribed lengths; torques and axial forces
  /// depend on (t, q, q̇) alone. Returns false if the right-hand side fails.
  bool powersAt(double t, const double* y, double* scratch) {
    if (has_prescribed_) {
      if (!rhs(t, y, scratch)) return false;
    } else {
      expand(t, y);
      generalizedForces(t);
    }
    actuatorOutputs();
    return true;
  }

  /// Whether anything does work: an actuator or a damper (else W_in = D = 0 and the
  /// Simulator skips their quadrature).
  bool hasWork() const { return has_work_; }

  /// Power dissipated by the dampers of the elastic links, Σ c_i l̇_i².
  double dissipation() const {
    double d = 0.0;
    for (int i = 0; i < model_.nlinks(); ++i)
      d += rules::damperPower(model_.link(i).damping, qd_[model_.idxLength(i)]);  // S2 · l̇
    return d;
  }

  double kinetic() { return kineticEnergy(model_, data_, q_, qd_); }
  double potential() { return potentialEnergy(model_, data_, q_); }

  const Vector& q() const { return q_; }
  const Vector& qd() const { return qd_; }
  const Vector& qdd() const { return qdd_; }
  const Vector& Q() const { return Q_; }
  const Vector& actuatorForces() const { return force_; }
  const Vector& actuatorPowers() const { return power_; }
  Data& data() { return data_; }
  const Joints& joints() const { return joints_; }
  /// Joints were given at construction (not the defaults).
  bool jointsGiven() const { return joints_given_; }
  /// Some link's joint is not the chart's (azimuthElevation): exosim then writes the joint
  /// angles, which mean something beyond φ, ψ.
  bool hasJointOtherThanChart() const { return exodyn::hasJointOtherThanChart(joints_); }
  const std::vector<ExternalForce>& externalForces() const { return external_; }
  /// The joint torques τ (2 × n) of the last generalizedForces (0 where there is no motor).
  const Eigen::Matrix2Xd& jointTorques() const { return tau_; }
  /// Link i's joint has a motor on axis k (0, 1) that the run applies: given and not 0, and
  /// not the second axis of a hinge (docs/model.md §12).
  bool motorUsed(int i, int k) const {
    return !(k == 1 && joints_.joint(i).kind == JointKind::Hinge) &&
           !inputs_[static_cast<std::size_t>(i)].joint_motor[k].isZero();
  }
  /// Some joint motor is applied (motorUsed).
  bool hasMotors() const { return has_motors_; }

  /// The joint angles θ and rates θ̇ (2 × n each, in jdata.theta, jdata.theta_dot) at the
  /// current q, q̇ (docs/model.md §12, A1, A2). Allocation-free.
  const JointData& jointOutputs() {
    computeFrames(model_, data_, q_);
    computeJointFrames(model_, joints_, data_, jdata_);
    jointRatesFromFrames(model_, joints_, data_, jdata_, qd_);
    return jdata_;
  }

 private:
  static Model withoutPrescribedSprings(const Model& model, const std::vector<LinkInputs>& inputs) {
    return exodyn::withoutPrescribedSprings(model, prescribedFlags(inputs));
  }

  /// Q from the inputs at (t, q, q̇): the absolute-coordinate torques and axial forces (a
  /// prescribed row gets none), plus the joint motors (T1) and the external forces (X1),
  /// whose share on a prescribed row stays in Q (the length actuator's F_i is what it adds).
  void generalizedForces(double t) {
    for (int i = 0; i < model_.nlinks(); ++i) {
      const LinkInputs& in = inputs_[static_cast<std::size_t>(i)];
      const int f = model_.idxPhi(i), p = model_.idxPsi(i), r = model_.idxLength(i);
      Q_[f] = in.torque_phi.value(t, q_[f], qd_[f]);
      Q_[p] = in.torque_psi.value(t, q_[p], qd_[p]);
      Q_[r] = prescribed(i) ? 0.0 : in.axial_force.value(t);
    }
    Q_inputs_ = Q_;
    if (!has_motors_ && external_.empty()) return;
    computeFrames(model_, data_, q_);
    if (has_motors_) {
      // T1: Q += Σ τᵀ ∂θ/∂q, with τ of each motor at the joint angles and rates (A1, A2).
      computeJointFrames(model_, joints_, data_, jdata_);
      jointRatesFromFrames(model_, joints_, data_, jdata_, qd_);
      for (int i = 0; i < model_.nlinks(); ++i)
        for (int k = 0; k < 2; ++k) {
          const Torque& m = inputs_[static_cast<std::size_t>(i)].joint_motor[k];
          tau_(k, i) = motorUsed(i, k) ? m.value(t, jdata_.theta(k, i), jdata_.theta_dot(k, i)) : 0.0;
        }
      Q_ += jointMotorForcesFromFrames(model_, joints_, data_, jdata_, tau_);
    }
    // X1: Q += J_pointᵀ F for each external force.
    for (std::size_t e = 0; e < external_.size(); ++e) {
      const ExternalForce& f = external_[e];
      const Eigen::Index c = static_cast<Eigen::Index>(e);
      for (int k = 0; k < 3; ++k) ext_force_(k, c) = f.force[k].value(t);  // in f.frame
      addPointForce(model_, data_, f.link, f.at, f.frame * ext_force_.col(c), Q_);
      // The point's velocity in the force's frame: each component's power is F_k v_k.
      ext_velocity_.col(c) = f.frame.transpose() * pointVelocity(model_, data_, f.link, f.at, qd_);
    }
  }

  Model model_;
  std::vector<LinkInputs> inputs_;
  Data data_;
  std::vector<int> free_, prescribed_;
  std::vector<Actuator> actuators_;
  Vector q_, qd_, qdd_, Q_, rhs_f_, power_, force_;
  /// The absolute-coordinate inputs alone (torques on φ, ψ, axial forces): the forces of
  /// those actuators, before the joint motors and external forces are added into Q_.
  Vector Q_inputs_;
  Matrix Mff_;
  Eigen::LLT<Matrix> llt_;
  // O(n) path with imposed lengths.
  ConstrainedDynamics constrained_;
  Vector link_force_, prescribed_force_;
  bool has_prescribed_ = false;  ///< a prescribed (not rigid) length: its power needs F_p
  bool dense_ = false;
  bool has_work_ = false;
  // The evaluation stamp of evaluatedAt and the path of the last rhs (solveFactored).
  bool evaluated_ = false, last_dense_ = false, rod_accelerations_ = false;
  double last_t_ = 0.0;
  // Joints, joint motors and external forces (docs/model.md §12).
  bool joints_given_ = false;
  Joints joints_;
  JointData jdata_;
  std::vector<ExternalForce> external_;
  bool has_motors_ = false;
  Eigen::Matrix2Xd tau_;
  Eigen::Matrix3Xd ext_force_, ext_velocity_;
};

}  // namespace sim
}  // namespace exodyn
