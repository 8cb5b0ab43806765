// exodyn — forward sensitivities of a simulation with SUNDIALS CVODES (docs/simulation.md §8):
// s_j = ∂x/∂p_j of the trajectory and ∂metric/∂p_j of the work integrals, for model
// parameters per link, sine parameters of the inputs and initial conditions. Target
// exodyn::sim (which links CVODES, a superset of CVODE).
//
// The sensitivity right-hand side ṡ_j = (∂f/∂x) s_j + ∂f/∂p_j is formed from the analytic
// derivatives of the inverse dynamics (derivatives.hpp, docs/model.md §14): with Q = ID(q,
// q̇, q̈; p) (N2) holding on the free rows f, implicit differentiation gives
//   M_ff δq̈_f = δQ_in,f − (∂ID/∂q δq + ∂ID/∂q̇ δq̇ + M_:p δq̈_p + ∂ID/∂p δp)_f,
// δq the full direction (s_j on the free coordinates, the signal's ∂Δl/∂p on imposed
// lengths), so all directions share one factor of M_ff per call.
#pragma once

#include <cvodes/cvodes.h>
#include <sunnonlinsol/sunnonlinsol_fixedpoint.h>

#include <Eigen/Cholesky>
#include <Eigen/Core>

#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include "exodyn/derivatives.hpp"
#include "exodyn/sim/input_derivatives.hpp"
#include "exodyn/sim/simulator.hpp"

namespace exodyn {
namespace sim {

/// One parameter of a sensitivity run.
struct SensitivityParameter {
  enum class Kind {
    Link,     ///< a model parameter of link `link` (rules::LinkParameter)
    Signal,   ///< a field of the sine (or PD gain) of one input of link `link`
    Initial,  ///< the initial value of q[coordinate] (rate: of q̇[coordinate])
  };
  /// The input of link `link` whose field is the parameter: a torque on φ or ψ, the axial
  /// force, a prescribed Δl(t), or the motor on axis 1 or 2 of the link's joint (T1).
  enum class Input { TorquePhi, TorquePsi, AxialForce, DeltaLength, JointMotor1, JointMotor2 };
  /// A sine's fields, or a PD motor's gains; `reference`: the field is of a PD motor's
  /// reference angle rather than of an open-loop signal.
  enum class Field { Offset, Amplitude, Omega, Phase, Kp, Kd };
  Kind kind = Kind::Link;
  int link = 0;  ///< 0-based
  rules::LinkParameter parameter = rules::kMass;
  Input input = Input::TorquePhi;
  Field field = Field::Amplitude;
  int coordinate = 0;
  bool rate = false;
  std::string name;  ///< for messages and columns (exosim: the config's key path)

  static SensitivityParameter linkParameter(int link, rules::LinkParameter p, std::string name) {
    SensitivityParameter s;
    s.kind = Kind::Link;
    s.link = link;
    s.parameter = p;
    s.name = std::move(name);
    return s;
  }
  static SensitivityParameter signal(int link, Input in, Field f, std::string name) {
    SensitivityParameter s;
    s.kind = Kind::Signal;
    s.link = link;
    s.input = in;
    s.field = f;
    s.name = std::move(name);
    return s;
  }
  static SensitivityParameter initial(int coordinate, bool rate, std::string name) {
    SensitivityParameter s;
    s.kind = Kind::Initial;
    s.coordinate = coordinate;
    s.rate = rate;
    s.name = std::move(name);
    return s;
  }
};

/// ∂(value, rate, acceleration)/∂field of a sine offset + A sin(ω t + φ) at t (the chain
/// rule of Signal::eval, docs/simulation.md §8.1). Fields Kp, Kd give 0.
inline void sineFieldDerivative(const Signal& s, SensitivityParameter::Field f, double t, double& dv,
                                double& dr, double& da) {
  using F = SensitivityParameter::Field;
  const double A = s.amplitude, w = s.omega, arg = w * t + s.phase, sn = std::sin(arg), cs = std::cos(arg);
  dv = dr = da = 0.0;
  switch (f) {
    case F::Offset: dv = 1.0; return;
    case F::Amplitude: dv = sn; dr = w * cs; da = -w * w * sn; return;
    case F::Phase: dv = A * cs; dr = -A * w * sn; da = -A * w * w * cs; return;
    case F::Omega:
      dv = A * t * cs;
      dr = A * cs - A * w * t * sn;
      da = -2.0 * A * w * sn - A * w * w * t * cs;
      return;
    case F::Kp:
    case F::Kd: return;
  }
}

/// ∂M/∂field of a torque M = value(t, angle, rate) (Torque::value) at fixed angle and rate:
/// a field of an open-loop sine, of a PD motor's sine reference (kp ∂ref + kd ∂ref'), or a PD
/// gain (ref − angle, ref' − rate); docs/simulation.md §2.3, §8.1.
inline double torqueFieldDerivative(const Torque& tq, SensitivityParameter::Field f, double t, double angle,
                                    double rate) {
  using F = SensitivityParameter::Field;
  if (tq.kind == Torque::Kind::PD && (f == F::Kp || f == F::Kd)) {
    double v = 0, r = 0, a = 0;
    tq.signal.eval(t, v, r, a);
    return f == F::Kp ? v - angle : r - rate;
  }
  double dv = 0, dr = 0, da = 0;
  sineFieldDerivative(tq.signal, f, t, dv, dr, da);
  return tq.kind == Torque::Kind::PD ? tq.kp * dv + tq.kd * dr : dv;
}

/// The forward sensitivities of one Simulator's runs: attach with Simulator::setHooks(&s)
/// (the run must use CVODES: method bdf or adams, or auto). During the run, sample() callbacks see the sensitivities
/// of the sample (stateSensitivity()); after it, the work metrics' (docs/simulation.md §8).
class Sensitivity : public RunHooks {
 public:
  using Vector = Eigen::VectorXd;
  using Matrix = Eigen::MatrixXd;

  /// Throws std::invalid_argument naming the parameter or the feature that is not
  /// supported (a field of a signal that is not a sine, a PD gain of an open-loop torque, a
  /// table's value, the method erk, …).
  /// `error_control`: the sensitivities enter CVODES' error test. Off by default, as in
  /// CVODES itself: the run then takes the plain run's steps (half as many as with it on the
  /// leg of bench_sensitivity) and the sensitivities are as accurate as those steps and the
  /// corrector's convergence test make them, which the finite-difference tests check
  /// (docs/simulation.md §8.3, §8.4). On: their local errors are controlled as the state's.
  Sensitivity(Simulator& sim, std::vector<SensitivityParameter> params, bool error_control = false)
      : sim_(sim), sys_(sim.system()), params_(std::move(params)), data_(sys_.model()), dd_(sys_.model()),
        error_control_(error_control), joint_inputs_(sys_) {
    const Model& m = sys_.model();
    const int n = m.nlinks(), nq = m.nq();
    if (params_.empty()) throw std::invalid_argument("no sensitivity parameter given");
    for (const SensitivityParameter& p : params_) {
      const std::string where = "sensitivity parameter '" + p.name + "': ";
      if (p.kind == SensitivityParameter::Kind::Initial) {
        if (p.coordinate < 0 || p.coordinate >= nq) throw std::invalid_argument(where + "no such coordinate");
        bool free = false;
        for (int r : sys_.freeCoordinates()) free = free || r == p.coordinate;
        if (!free)
          throw std::invalid_argument(where + "the coordinate is imposed (a prescribed or rigid length): its initial "
                                              "value is not a parameter of the run");
        continue;
      }
      if (p.link < 0 || p.link >= n) throw std::invalid_argument(where + "no such link");
      if (p.kind == SensitivityParameter::Kind::Link) {
        uses_link_params_ = true;
        continue;
      }
      using I = SensitivityParameter::Input;
      using F = SensitivityParameter::Field;
      if (p.input == I::DeltaLength && !(sys_.prescribed(p.link) && !sys_.rigid(p.link)))
        throw std::invalid_argument(where + "the link's length is not prescribed");
      if ((p.input == I::AxialForce) && sys_.prescribed(p.link))
        throw std::invalid_argument(where + "the link's length is imposed: its axial force is not used");
      if (p.input == I::JointMotor2 && sys_.joints().joint(p.link).kind == JointKind::Hinge)
        throw std::invalid_argument(where + "the link's joint is a hinge: it has one motor (axis 1)");
      if (isMotor(p.input) && !sys_.motorUsed(p.link, motorAxis(p.input)))
        throw std::invalid_argument(where + "the link's joint has no motor on that axis (or its torque is 0)");
      const Torque* tq = torqueOf(p);
      if (p.field == F::Kp || p.field == F::Kd) {
        if (!tq || tq->kind != Torque::Kind::PD) throw std::invalid_argument(where + "the input is not a PD motor");
        continue;
      }
      if (signalOf(p).kind != Signal::Kind::Sine)
        throw std::invalid_argument(where + "the signal is not a sine (only a sine's offset, amplitude, omega and "
                                            "phase are parameters)");
    }
    const int np = static_cast<int>(params_.size());
    dq_.setZero(nq, np);
    dQx_.setZero(nq, np);
    dPx_.setZero(static_cast<Eigen::Index>(sys_.actuators().size()), np);
    dqd_.setZero(nq, np);
    dqdd_.setZero(nq, np);
    rhs_.setZero(sys_.nfree(), np);
    Mff_.setZero(sys_.nfree(), sys_.nfree());
    llt_.compute(Matrix::Identity(sys_.nfree(), sys_.nfree()));
    dwork_.setZero(np);
    dpos_.setZero(static_cast<Eigen::Index>(sys_.actuators().size()), np);
    dneg_.setZero(static_cast<Eigen::Index>(sys_.actuators().size()), np);
    scratch_.resize(static_cast<std::size_t>(sys_.nstate()));
    // The directional evaluation (§8.3): per-(t, y) partials, per-direction work vectors.
    key_y_.assign(static_cast<std::size_t>(sys_.nstate()), 0.0);
    dir_acc_.setZero(3, n);
    dir_b_.setZero(nq);
    dir_x_.setZero(nq);
    dir_xdd_.setZero(nq);
    dir_tau_.setZero(nq);
    dforce_.setZero(static_cast<Eigen::Index>(sys_.prescribedLinks().size()), np);
    dir_force_.setZero(static_cast<Eigen::Index>(sys_.prescribedLinks().size()));
  }
  ~Sensitivity() override { release(); }

  /// How the sensitivity right-hand side is evaluated (docs/simulation.md §8.3).
  enum class Evaluation {
    /// Directional derivatives: the link partials of the inverse dynamics (D1–D5) once per
    /// (t, y), applied to each direction in O(n), then one solve per direction with the
    /// factor of M_ff the plain right-hand side left at the same (t, y). The default.
    Directional,
    /// The full matrices ∂ID/∂q, ∂ID/∂q̇, M, all 6n parameter columns and a dense Cholesky
    /// of M_ff at every call (the first implementation; kept as a reference for the tests).
    Dense,
  };
  /// CVODES' sensitivity corrector (CV_STAGGERED, the default, or CV_SIMULTANEOUS).
  enum class Corrector { Staggered, Simultaneous };
  void setEvaluation(Evaluation e) { evaluation_ = e; key_valid_ = false; }
  Evaluation evaluation() const { return evaluation_; }
  void setCorrector(Corrector c) { corrector_ = c; }
  Corrector corrector() const { return corrector_; }
  Sensitivity(const Sensitivity&) = delete;
  Sensitivity& operator=(const Sensitivity&) = delete;

  const std::vector<SensitivityParameter>& parameters() const { return params_; }
  int nparams() const { return static_cast<int>(params_.size()); }

  /// At a sample (in the Simulator's callback): ∂q/∂p_j and ∂q̇/∂p_j of the full
  /// coordinates (3n × np; imposed lengths by their signal).
  const Matrix& dq() const { return dq_; }
  const Matrix& dqd() const { return dqd_; }
  /// After the run: ∂W_in/∂p_j, and per actuator (rows in actuator order) ∂W⁺/∂p_j, ∂W⁻/∂p_j.
  const Vector& dWorkIn() const { return dwork_; }
  const Matrix& dPositiveWork() const { return dpos_; }
  const Matrix& dNegativeWork() const { return dneg_; }

  // ---- RunHooks --------------------------------------------------------------------------

  std::string attach(detail::Integrator& integ, SUNContext ctx, N_Vector y) override {
    release();
    dwork_.setZero();
    dpos_.setZero();
    dneg_.setZero();
    if (integ.erk())
      return "sensitivities need CVODES (method bdf, adams or auto); ARKODE's method erk has no forward "
             "sensitivities: use method bdf";
    mem_ = integ.memory();
    const int np = nparams(), ns = sys_.nstate(), nf = sys_.nfree();
    yS_ = N_VCloneVectorArray(np, y);
    if (!yS_) return "N_VCloneVectorArray failed";
    for (int j = 0; j < np; ++j) {
      double* s = N_VGetArrayPointer(yS_[j]);
      for (int k = 0; k < ns; ++k) s[k] = 0.0;
      const SensitivityParameter& p = params_[static_cast<std::size_t>(j)];
      if (p.kind != SensitivityParameter::Kind::Initial) continue;
      for (int k = 0; k < nf; ++k)
        if (sys_.freeCoordinates()[static_cast<std::size_t>(k)] == p.coordinate) s[p.rate ? nf + k : k] = 1.0;
    }
    pbar_.assign(static_cast<std::size_t>(np), 1.0);
    for (int j = 0; j < np; ++j) {
      const double v = std::abs(value(params_[static_cast<std::size_t>(j)]));
      if (v > 0 && std::isfinite(v)) pbar_[static_cast<std::size_t>(j)] = v;
    }
    int flag = CVodeSensInit(mem_, np, corrector_ == Corrector::Simultaneous ? CV_SIMULTANEOUS : CV_STAGGERED,
                             &Sensitivity::sensRhs, yS_);
    if (flag == 0) flag = CVodeSetSensParams(mem_, nullptr, pbar_.data(), nullptr);
    if (flag == 0) flag = CVodeSensEEtolerances(mem_);
    if (flag == 0) flag = CVodeSetSensErrCon(mem_, error_control_ ? SUNTRUE : SUNFALSE);
    if (flag == 0 && integ.method() == SimulationOptions::Method::Adams) {
      // Adams runs with fixed-point iteration and no linear solver (sim/integrators.hpp):
      // the staggered sensitivity corrector iterates the same way (CVODES' default for
      // sensitivities is a Newton solver, which needs one).
      nls_ = SUNNonlinSol_FixedPointSens(np, y, 0, ctx);
      if (!nls_) return "SUNNonlinSol_FixedPointSens failed";
      flag = CVodeSetNonlinearSolverSensStg(mem_, nls_);
    }
    if (flag != 0) return "CVODES sensitivity setup failed: " + integ.flagName(flag);
    t0_ = sim_.options().t_start;
    have_stepped_ = false;
    key_valid_ = false;
    return "";
  }

  void workNode(double t, double w) override {
    const Eigen::Index na = static_cast<Eigen::Index>(sys_.actuators().size());
    if (na == 0) return;
    if (!sensAt(t)) return;
    // powersAt left (q, q̇) (and q̈ with prescribed lengths) at (t, y) in the system.
    // A prescribed length's force F_p needs δq̈ (powersAt evaluated q̈ for it).
    if (sys_.powersNeedRhs()) {
      if (!(evaluation_ == Evaluation::Directional ? directionsAtSystemState(t) : directions(t))) return;
    } else if (joint_inputs_.active()) {
      jointInputDirections(t);
    }
    sys_.actuatorOutputs();
    const Vector& P = sys_.actuatorPowers();
    for (Eigen::Index a = 0; a < na; ++a) {
      const Actuator& act = sys_.actuators()[static_cast<std::size_t>(a)];
      for (int j = 0; j < nparams(); ++j) {
        const double dP = powerDerivative(act, a, j, t);
        // ∫ max(P, 0) dt: the derivative is ∫ [P > 0] ∂P/∂p dt, node by node (§8.2).
        (P[a] > 0 ? dpos_(a, j) : dneg_(a, j)) += w * dP;
        dwork_[j] += w * dP;
      }
    }
  }

  void sample(double t) override {
    if (!sensAt(t)) {
      dq_.setConstant(std::numeric_limits<double>::quiet_NaN());
      dqd_ = dq_;
      return;
    }
    // dq_, dqd_ now hold the sample's full directions (sensAt).
  }

  /// The sensitivity right-hand side at (t, y) for the directions S (ns × np, column-major)
  /// into Sdot: ṡ_j = [δq̇_f; δq̈_f]. For tests and benchmarks; returns false if M_ff is not
  /// positive definite.
  bool sensitivityRhs(double t, const double* y, const double* S, double* Sdot) {
    const int ns = sys_.nstate(), np = nparams();
    s_ptr_.assign(static_cast<std::size_t>(np), nullptr);
    out_ptr_.assign(static_cast<std::size_t>(np), nullptr);
    for (int j = 0; j < np; ++j) {
      s_ptr_[static_cast<std::size_t>(j)] = S + static_cast<std::ptrdiff_t>(j) * ns;
      out_ptr_[static_cast<std::size_t>(j)] = Sdot + static_cast<std::ptrdiff_t>(j) * ns;
    }
    return evaluate(t, y) == 0;
  }

 private:
  using Par = SensitivityParameter;

  static bool isMotor(Par::Input in) { return in == Par::Input::JointMotor1 || in == Par::Input::JointMotor2; }
  static int motorAxis(Par::Input in) { return in == Par::Input::JointMotor2 ? 1 : 0; }

  /// The torque whose field p is (M_φ, M_ψ or a joint motor), nullptr for the axial force
  /// and Δl.
  const Torque* torqueOf(const SensitivityParameter& p) const {
    const LinkInputs& in = sys_.inputs()[static_cast<std::size_t>(p.link)];
    switch (p.input) {
      case Par::Input::TorquePhi: return &in.torque_phi;
      case Par::Input::TorquePsi: return &in.torque_psi;
      case Par::Input::JointMotor1: return &in.joint_motor[0];
      case Par::Input::JointMotor2: return &in.joint_motor[1];
      case Par::Input::AxialForce:
      case Par::Input::DeltaLength: return nullptr;
    }
    return nullptr;
  }

  const Signal& signalOf(const SensitivityParameter& p) const {
    const LinkInputs& in = sys_.inputs()[static_cast<std::size_t>(p.link)];
    if (const Torque* tq = torqueOf(p)) return tq->signal;
    return p.input == Par::Input::AxialForce ? in.axial_force : in.delta_length;
  }

  /// The parameter's current value (for CVODES' scaling pbar).
  double value(const SensitivityParameter& p) const {
    if (p.kind == Par::Kind::Initial) return 0.0;
    if (p.kind == Par::Kind::Link) {
      const Link& L = sys_.model().link(p.link);
      const double v[] = {L.mass, L.inertia, L.com_ratio, L.rest_length, L.stiffness, L.damping};
      return v[static_cast<int>(p.parameter)];
    }
    const Torque* tq = torqueOf(p);
    const Signal& s = signalOf(p);
    switch (p.field) {
      case Par::Field::Offset: return s.offset;
      case Par::Field::Amplitude: return s.amplitude;
      case Par::Field::Omega: return s.omega;
      case Par::Field::Phase: return s.phase;
      case Par::Field::Kp: return tq ? tq->kp : 0.0;
      case Par::Field::Kd: return tq ? tq->kd : 0.0;
    }
    return 0.0;
  }

  void release() {
    if (yS_) N_VDestroyVectorArray(yS_, nparams());
    yS_ = nullptr;
    if (nls_) SUNNonlinSolFree(nls_);
    nls_ = nullptr;
  }

  /// The sensitivities at t from CVODES (S0 at the start) into s_ptr_, then the full
  /// directions' positions and rates (dq_, dqd_) at t.
  bool sensAt(double t) {
    if (!yS_) return false;
    if (t != t0_ || have_stepped_) {
      if (CVodeGetSensDky(mem_, t, 0, yS_) != CV_SUCCESS) {
        if (t != t0_) return false;
      } else {
        have_stepped_ = true;
      }
    }
    s_ptr_.assign(static_cast<std::size_t>(nparams()), nullptr);
    for (int j = 0; j < nparams(); ++j) s_ptr_[static_cast<std::size_t>(j)] = N_VGetArrayPointer(yS_[j]);
    loadDirections(t);
    return true;
  }

  /// dq_, dqd_ (and dqdd_ of the imposed rows) from s_ptr_ and the signals at t.
  void loadDirections(double t) {
    const Model& m = sys_.model();
    const int nf = sys_.nfree();
    for (int j = 0; j < nparams(); ++j) {
      const double* s = s_ptr_[static_cast<std::size_t>(j)];
      const SensitivityParameter& p = params_[static_cast<std::size_t>(j)];
      for (int k = 0; k < nf; ++k) {
        const int r = sys_.freeCoordinates()[static_cast<std::size_t>(k)];
        dq_(r, j) = s[k];
        dqd_(r, j) = s[nf + k];
      }
      for (int i : sys_.prescribedLinks()) {
        const int r = m.idxLength(i);
        double dv = 0, dr = 0, da = 0;
        if (p.kind == Par::Kind::Signal && p.link == i && p.input == Par::Input::DeltaLength)
          sineFieldDerivative(sys_.inputs()[static_cast<std::size_t>(i)].delta_length, p.field, t, dv, dr, da);
        if (p.kind == Par::Kind::Link && p.link == i && p.parameter == rules::kRestLength) dv = 1.0;
        dq_(r, j) = dv;
        dqd_(r, j) = dr;
        dqdd_(r, j) = da;
      }
    }
  }

  /// ∂Q_in/∂p_j (direct) + ∂Q_in/∂q δq + ∂Q_in/∂q̇ δq̇ of the input on row `row` of link i
  /// (the torques on φ, ψ and the axial force; 0 on imposed rows).
  double inputDerivative(int j, int i, int coord, double t) const {
    const Model& m = sys_.model();
    const LinkInputs& in = sys_.inputs()[static_cast<std::size_t>(i)];
    const SensitivityParameter& p = params_[static_cast<std::size_t>(j)];
    const int row = coord == 0 ? m.idxPhi(i) : coord == 1 ? m.idxPsi(i) : m.idxLength(i);
    double d = 0.0;
    if (coord < 2) {
      const Torque& tq = coord == 0 ? in.torque_phi : in.torque_psi;
      const Par::Input mine = coord == 0 ? Par::Input::TorquePhi : Par::Input::TorquePsi;
      const bool own = p.kind == Par::Kind::Signal && p.link == i && p.input == mine;
      // M = kp (ref − q) + kd (ref' − q̇) (docs/simulation.md §2.3).
      if (tq.kind == Torque::Kind::PD) d -= tq.kp * dq_(row, j) + tq.kd * dqd_(row, j);
      if (own) d += torqueFieldDerivative(tq, p.field, t, sys_.q()[row], sys_.qd()[row]);
      return d;
    }
    if (sys_.prescribed(i)) return 0.0;
    if (p.kind == Par::Kind::Signal && p.link == i && p.input == Par::Input::AxialForce) {
      double dv = 0, dr = 0, da = 0;
      sineFieldDerivative(in.axial_force, p.field, t, dv, dr, da);
      d += dv;
    }
    return d;
  }

  /// ∂ID/∂p_j on every row (the link-parameter column of dtau_dp; 0 for a prescribed link's
  /// spring and damper, which the run removes).
  double idParameter(int row, int j) const {
    const SensitivityParameter& p = params_[static_cast<std::size_t>(j)];
    if (p.kind != Par::Kind::Link) return 0.0;
    if (sys_.prescribed(p.link) &&
        (p.parameter == rules::kStiffness || p.parameter == rules::kDamping))
      return 0.0;
    return dd_.dtau_dp(row, parameterIndex(sys_.model(), p.link, p.parameter));
  }

  /// With (q, q̇, q̈) of the system at t and dq_, dqd_ loaded: δq̈ of every direction into
  /// dqdd_ (free rows; the imposed rows are the signal's), through the derivatives of the
  /// inverse dynamics at q̈ and one Cholesky factor of M_ff.
  /// Returns false if M_ff is not positive definite.
  bool directions(double t) {
    const Model& m = sys_.model();
    const int nf = sys_.nfree(), np = nparams();
    computeInverseDynamicsDerivatives(m, data_, dd_, sys_.q(), sys_.qd(), sys_.qdd());
    if (uses_link_params_) computeInverseDynamicsParameterDerivatives(m, data_, dd_, sys_.q(), sys_.qd(), sys_.qdd());
    for (int a = 0; a < nf; ++a) {
      const int ra = sys_.freeCoordinates()[static_cast<std::size_t>(a)];
      for (int b = 0; b < nf; ++b) Mff_(a, b) = data_.M(ra, sys_.freeCoordinates()[static_cast<std::size_t>(b)]);
    }
    llt_.compute(Mff_);
    if (llt_.info() != Eigen::Success) return false;
    if (joint_inputs_.active()) jointInputDirections(t);
    // Residual of the free rows: δQ_in − ∂ID/∂q δq − ∂ID/∂q̇ δq̇ − M_:p δq̈_p − ∂ID/∂p, δQ_in
    // with the joint motors' and external forces' δQ (dQx_).
    for (int a = 0; a < nf; ++a) {
      const int ra = sys_.freeCoordinates()[static_cast<std::size_t>(a)];
      const int link = ra % m.nlinks(), coord = ra / m.nlinks();
      for (int j = 0; j < np; ++j) {
        double r = inputDerivative(j, link, coord, t) + dQx_(ra, j) - dd_.dtau_dq.row(ra).dot(dq_.col(j)) -
                   dd_.dtau_dv.row(ra).dot(dqd_.col(j)) - idParameter(ra, j);
        for (int i : sys_.prescribedLinks()) r -= data_.M(ra, m.idxLength(i)) * dqdd_(m.idxLength(i), j);
        rhs_(a, j) = r;
      }
    }
    llt_.solveInPlace(rhs_);
    for (int j = 0; j < np; ++j)
      for (int a = 0; a < nf; ++a) dqdd_(sys_.freeCoordinates()[static_cast<std::size_t>(a)], j) = rhs_(a, j);
    return true;
  }

  // ---- Directional evaluation (Evaluation::Directional, docs/simulation.md §8.3) ----------
  // The same equation as directions(), M_ff δq̈_f = [δQ_in − ∂ID/∂q δq − ∂ID/∂q̇ δq̇ −
  // ∂ID/∂p δp]_f − M_fp δq̈_p, evaluated without the full matrices: the per-link partials of
  // derivatives.hpp (detail::linkPartials, D1–D5) and the parameter columns (D6) depend on
  // (t, y) only and are kept for all calls at the same (t, y) (CVODES' sensitivity Newton
  // iterations); per direction, ∂ID/∂x δx = J_iᵀ Σ_j μ_ij (∂a_j/∂q_j δq_j + ∂a_j/∂q̇_j δq̇_j)
  // + (own terms)_i δx_i in O(n) (the block formula of computeInverseDynamicsDerivatives
  // applied to a vector, N1 for the μ-sum), then SimulationSystem::solveFactored with the
  // plain right-hand side's factor, which also gives δF_p of each prescribed length.

  /// The partials at the system's current state (t, q, q̇, q̈ as its last rhs() left them),
  /// unless they are already those of that state.
  void partialsAtSystemState(double t) {
    const int nf = sys_.nfree();
    bool same = key_valid_ && key_t_ == t;
    for (int k = 0; k < nf && same; ++k) {
      const int r = sys_.freeCoordinates()[static_cast<std::size_t>(k)];
      same = key_y_[static_cast<std::size_t>(k)] == sys_.q()[r] && key_y_[static_cast<std::size_t>(nf + k)] == sys_.qd()[r];
    }
    if (same) return;
    const Model& m = sys_.model();
    sys_.packState(sys_.q(), sys_.qd(), key_y_.data());
    key_t_ = t;
    key_valid_ = true;
    // Frames, rod accelerations a_j, their μ-sums F and prefix sums at q̈ (N1, N2): those
    // the plain right-hand side left in the system's data (its O(n) path), else by
    // inverseDynamics into data_.
    Data* d = &data_;
    if (sys_.rodAccelerationsInData()) {
      d = &sys_.data();
      d->rod_acceleration = d->fd_sol;
      exodyn::detail::muWeightedSum(m, *d, d->rod_acceleration);
    } else {
      inverseDynamics(m, data_, sys_.q(), sys_.qd(), sys_.qdd());
    }
    exodyn::detail::linkPartials(m, *d, dd_, sys_.qd(), sys_.qdd());  // D1–D5
    if (uses_link_params_) exodyn::detail::regressorFromSums(m, *d, dd_, sys_.qd(), sys_.qdd());  // D6
    for (int j = 0; j < nparams(); ++j) {  // ∂ID/∂p: only the columns asked for (D6)
      const SensitivityParameter& p = params_[static_cast<std::size_t>(j)];
      if (p.kind == Par::Kind::Link)
        exodyn::detail::parameterColumnFromRegressor(m, dd_, p.link, p.parameter,
                                                     dd_.dtau_dp.col(parameterIndex(m, p.link, p.parameter)));
    }
  }

  /// dir_tau_ = ∂ID/∂q δq + ∂ID/∂q̇ δq̇ + ∂ID/∂p δp of direction j at fixed q̈ (the partials
  /// loaded): D1–D5 applied to the vector, O(n).
  void inverseDynamicsDirection(int j) {
    const Model& m = sys_.model();
    const int n = m.nlinks();
    for (int k = 0; k < n; ++k) {
      const Eigen::Vector3d x(dq_(m.idxPhi(k), j), dq_(m.idxPsi(k), j), dq_(m.idxLength(k), j));
      const Eigen::Vector3d v(dqd_(m.idxPhi(k), j), dqd_(m.idxPsi(k), j), dqd_(m.idxLength(k), j));
      dir_acc_.col(k) = dd_.acc_dq.block<3, 3>(0, 3 * k) * x + dd_.acc_dv.block<3, 3>(0, 3 * k) * v;
    }
    exodyn::detail::muWeightedSum(m, data_, dir_acc_);  // Σ_j μ_ij δa_j (N1) into data_.mu_sum
    for (int k = 0; k < n; ++k) {
      const Eigen::Vector3d x(dq_(m.idxPhi(k), j), dq_(m.idxPsi(k), j), dq_(m.idxLength(k), j));
      const Eigen::Vector3d v(dqd_(m.idxPhi(k), j), dqd_(m.idxPsi(k), j), dqd_(m.idxLength(k), j));
      const Eigen::Vector3d own = dd_.own_dq.block<3, 3>(0, 3 * k) * x + dd_.own_dv.block<3, 3>(0, 3 * k) * v +
                                  dd_.jacobian.block<3, 3>(0, 3 * k).transpose() * data_.mu_sum.col(k);  // J2
      dir_tau_[m.idxPhi(k)] = own[0];
      dir_tau_[m.idxPsi(k)] = own[1];
      dir_tau_[m.idxLength(k)] = own[2];
    }
    const SensitivityParameter& p = params_[static_cast<std::size_t>(j)];
    if (p.kind == Par::Kind::Link && !(sys_.prescribed(p.link) && (p.parameter == rules::kStiffness ||
                                                                   p.parameter == rules::kDamping)))
      dir_tau_ += dd_.dtau_dp.col(parameterIndex(m, p.link, p.parameter));
  }

  /// directions() by the directional evaluation at the system's current state, which must
  /// be that of a successful rhs() (evaluatedAt): δq̈ into dqdd_, δF_p into dforce_.
  bool directionsAtSystemState(double t) {
    const Model& m = sys_.model();
    partialsAtSystemState(t);
    // δQ of the joint motors and external forces (dQx_; recomputes the frames at the same q
    // only, which leaves the factor and the partials as they are).
    if (joint_inputs_.active()) jointInputDirections(t);
    for (int j = 0; j < nparams(); ++j) {
      inverseDynamicsDirection(j);
      for (int i = 0; i < m.nlinks(); ++i)
        for (int c = 0; c < 3; ++c) {
          const int row = c == 0 ? m.idxPhi(i) : c == 1 ? m.idxPsi(i) : m.idxLength(i);
          dir_b_[row] = inputDerivative(j, i, c, t) + dQx_(row, j) - dir_tau_[row];
        }
      dir_xdd_ = dqdd_.col(j);  // the imposed rows: the signal's δl̈_p
      sys_.solveFactored(dir_b_, dir_xdd_, dir_x_, dir_force_);
      for (int r : sys_.freeCoordinates()) dqdd_(r, j) = dir_x_[r];
      dforce_.col(j) = dir_force_;
    }
    return true;
  }

  /// With dq_, dqd_ loaded at t and the system's (q, q̇): δQ of the joint motors and external
  /// forces into dQx_ and the derivatives of their actuators' powers into dPx_, direction by
  /// direction (JointInputDerivatives: T1, X1 by a dual number); a joint motor's own
  /// parameter adds its direct ∂τ/∂p (torqueFieldDerivative at the joint angle and rate).
  void jointInputDirections(double t) {
    const JointData* jd = nullptr;  // θ, θ̇ at (q, q̇), for the direct terms
    for (int j = 0; j < nparams(); ++j) {
      const SensitivityParameter& p = params_[static_cast<std::size_t>(j)];
      int link = -1, axis = 0;
      double direct = 0.0;
      if (p.kind == Par::Kind::Signal && isMotor(p.input)) {
        if (!jd) jd = &sys_.jointOutputs();
        link = p.link;
        axis = motorAxis(p.input);
        direct = torqueFieldDerivative(*torqueOf(p), p.field, t, jd->theta(axis, link), jd->theta_dot(axis, link));
      }
      joint_inputs_.evaluate(t, dq_.col(j), dqd_.col(j), link, axis, direct);
      dQx_.col(j) = joint_inputs_.dQ();
      for (std::size_t a = 0; a < sys_.actuators().size(); ++a)
        dPx_(static_cast<Eigen::Index>(a), j) = joint_inputs_.powerDerivative(sys_.actuators()[a]);
    }
  }

  /// ∂P_a/∂p_j of actuator a at the system's state, dq_ … loaded (and dqdd_ for a prescribed
  /// length's force): P = f q̇_c, f the input or, for an imposed length, F_p = ID_p − Q_p
  /// (Q_p: an external force's share on the length); a joint motor's or an external force's
  /// from dPx_.
  double powerDerivative(const Actuator& act, Eigen::Index a, int j, double t) const {
    const Model& m = sys_.model();
    if (act.kind == Actuator::Kind::JointMotor || act.kind == Actuator::Kind::ExternalForce) return dPx_(a, j);
    const int c = act.coordinate;
    const double f = sys_.actuatorForces()[a], v = sys_.qd()[c];
    double df = 0.0;
    if (act.kind == Actuator::Kind::PrescribedLength && evaluation_ == Evaluation::Directional) {
      for (std::size_t k = 0; k < sys_.prescribedLinks().size(); ++k)
        if (sys_.prescribedLinks()[k] == act.link) df = dforce_(static_cast<Eigen::Index>(k), j);
    } else if (act.kind == Actuator::Kind::PrescribedLength) {
      df = dd_.dtau_dq.row(c).dot(dq_.col(j)) + dd_.dtau_dv.row(c).dot(dqd_.col(j)) +
           data_.M.row(c).dot(dqdd_.col(j)) + idParameter(c, j) - dQx_(c, j);
    } else {
      const int coord = act.kind == Actuator::Kind::TorquePhi ? 0 : act.kind == Actuator::Kind::TorquePsi ? 1 : 2;
      df = inputDerivative(j, act.link, coord, t);
    }
    (void)m;
    return df * v + f * dqd_(c, j);
  }

  /// ṡ_j into out_ptr_[j] for the directions s_ptr_[j] at (t, y): 0, or 1 (recoverable:
  /// M_ff not positive definite), or -1 (a non-finite value), as CVODES takes them.
  int evaluate(double t, const double* y) {
    if (evaluation_ == Evaluation::Directional) {
      // CVODES calls f at (t, y) just before (staggered: at the converged state): its
      // frames and factor serve, unless something evaluated the system elsewhere since.
      if (!sys_.evaluatedAt(t, y) && !sys_.rhs(t, y, scratch_.data())) return 1;
      loadDirections(t);
      if (!directionsAtSystemState(t)) return 1;
    } else {
      if (!sys_.rhs(t, y, scratch_.data())) return 1;
      loadDirections(t);
      if (!directions(t)) return 1;
    }
    const int nf = sys_.nfree();
    for (int j = 0; j < nparams(); ++j) {
      double* sd = out_ptr_[static_cast<std::size_t>(j)];
      for (int k = 0; k < nf; ++k) {
        const int r = sys_.freeCoordinates()[static_cast<std::size_t>(k)];
        sd[k] = dqd_(r, j);
        sd[nf + k] = dqdd_(r, j);
        if (!std::isfinite(sd[k]) || !std::isfinite(sd[nf + k])) return -1;
      }
    }
    return 0;
  }

  static int sensRhs(int Ns, double t, N_Vector y, N_Vector, N_Vector* yS, N_Vector* ySdot, void* user, N_Vector,
                     N_Vector) {
    auto* self = static_cast<Sensitivity*>(static_cast<Simulator*>(user)->hooks());
    self->s_ptr_.assign(static_cast<std::size_t>(Ns), nullptr);
    self->out_ptr_.assign(static_cast<std::size_t>(Ns), nullptr);
    for (int j = 0; j < Ns; ++j) {
      self->s_ptr_[static_cast<std::size_t>(j)] = N_VGetArrayPointer(yS[j]);
      self->out_ptr_[static_cast<std::size_t>(j)] = N_VGetArrayPointer(ySdot[j]);
    }
    return self->evaluate(t, N_VGetArrayPointer(y));
  }

  Simulator& sim_;
  SimulationSystem& sys_;
  std::vector<SensitivityParameter> params_;
  Data data_;
  DerivativeData dd_;
  bool error_control_ = false;
  bool uses_link_params_ = false;
  JointInputDerivatives joint_inputs_;
  /// δQ of the joint motors and external forces (nq × np) and their actuators' δP (na × np).
  Matrix dQx_, dPx_;
  SUNNonlinearSolver nls_ = nullptr;  ///< Adams: the sensitivities' fixed-point solver
  void* mem_ = nullptr;
  N_Vector* yS_ = nullptr;
  std::vector<double> pbar_, scratch_;
  std::vector<const double*> s_ptr_;
  std::vector<double*> out_ptr_;
  double t0_ = 0.0;
  bool have_stepped_ = false;
  Matrix dq_, dqd_, dqdd_, rhs_, Mff_;
  Eigen::LLT<Matrix> llt_;
  Vector dwork_;
  Matrix dpos_, dneg_;
  // Directional evaluation: the (t, y) of the partials in dd_, work vectors, δF_p per
  // prescribed link (rows) and direction.
  Evaluation evaluation_ = Evaluation::Directional;
  Corrector corrector_ = Corrector::Staggered;
  bool key_valid_ = false;
  double key_t_ = 0.0;
  std::vector<double> key_y_;
  Eigen::Matrix3Xd dir_acc_;
  Vector dir_b_, dir_x_, dir_xdd_, dir_tau_, dir_force_;
  Matrix dforce_;
};

}  // namespace sim
}  // namespace exodyn
