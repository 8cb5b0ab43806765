// Forward sensitivities of a run (sim/sensitivity.hpp, docs/simulation.md §8), checked
// against central finite differences that share none of its code: the sensitivity
// right-hand side (J s_j + ∂f/∂p_j) against the total directional difference of the plain
// right-hand side of systems built with p ± h, at random states and directions; and the
// whole run's final state and work against the difference of two runs at tight tolerances.
#include <catch2/catch.hpp>

#include <cmath>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "exodyn/sim/sensitivity.hpp"
#include "test_support.hpp"

namespace {

using exodyn::LinkInputs;
using exodyn::Signal;
using exodyn::Torque;
using namespace exodyn::rules;
using exodyn::sim::SensitivityParameter;
using Par = SensitivityParameter;

/// A three-link chain: link 1 elastic with a sine torque and a sine axial force, link 2
/// prescribed Δl(t) with PD motors, link 3 elastic and free.
struct Setup {
  exodyn::Model model;
  std::vector<LinkInputs> inputs;
  Eigen::VectorXd q0, qd0;
};

/// variant 1: link 2 elastic instead of prescribed (no imposed length: the plain
/// right-hand side's factor is forwardDynamicsRecursive's).
Setup makeSetup(int variant = 0) {
  Setup s;
  s.model = exotest::makeModel(exotest::chainParents(3), 5);
  s.inputs.resize(3);
  s.inputs[0].torque_phi = Torque::open(Signal::sine(0.2, 1.5, 3.0, 0.4));
  s.inputs[0].axial_force = Signal::sine(0.0, 20.0, 7.0, 0.1);
  s.inputs[1].length_mode = variant == 1 ? exodyn::LengthMode::Elastic : exodyn::LengthMode::Prescribed;
  s.inputs[1].delta_length = Signal::sine(0.0, 0.01, 4.0, -0.6);
  s.inputs[1].torque_phi = Torque::pd(Signal::sine(0.5, 0.3, 2.0, 0.0), 30.0, 2.0);
  s.inputs[1].torque_psi = Torque::pd(Signal::constant(-0.3), 20.0, 1.5);
  const auto st = exotest::randomState(s.model, 11);
  s.q0 = st.q;
  s.qd0 = 0.3 * st.qd;
  for (int i = 0; i < 3; ++i) {
    s.q0[s.model.idxPsi(i)] *= 0.5;
    s.q0[s.model.idxLength(i)] = s.model.link(i).rest_length * 1.001;
  }
  return s;
}

std::vector<Par> parameters(const exodyn::Model& m, int variant = 0) {
  if (variant == 1)
    return {Par::linkParameter(0, kStiffness, "k1"),
            Par::linkParameter(2, kMass, "m3"),
            Par::linkParameter(1, kDamping, "c2"),
            Par::linkParameter(1, kInertia, "I2"),
            Par::signal(0, Par::Input::TorquePhi, Par::Field::Phase, "Mphi_phase"),
            Par::signal(1, Par::Input::TorquePhi, Par::Field::Kd, "kd"),
            Par::initial(m.idxLength(1), true, "dl2_0")};
  return {Par::linkParameter(0, kStiffness, "k1"),
          Par::linkParameter(2, kMass, "m3"),
          Par::linkParameter(1, kRestLength, "l0_2"),
          Par::linkParameter(0, kComRatio, "n1"),
          Par::signal(1, Par::Input::DeltaLength, Par::Field::Amplitude, "dl_A"),
          Par::signal(0, Par::Input::TorquePhi, Par::Field::Phase, "Mphi_phase"),
          Par::signal(0, Par::Input::AxialForce, Par::Field::Omega, "F_omega"),
          Par::signal(1, Par::Input::TorquePhi, Par::Field::Kp, "kp"),
          Par::signal(1, Par::Input::TorquePhi, Par::Field::Offset, "ref_offset"),
          Par::initial(m.idxPsi(2), false, "psi3_0")};
}

/// The setup with parameter p moved by h (independently of sensitivity.hpp).
Setup perturbed(const Par& p, double h, int variant = 0) {
  Setup s = makeSetup(variant);
  if (p.kind == Par::Kind::Link) {
    exodyn::Link L = s.model.link(p.link);
    double* v[] = {&L.mass, &L.inertia, &L.com_ratio, &L.rest_length, &L.stiffness, &L.damping};
    *v[static_cast<int>(p.parameter)] += h;
    s.model.setLink(p.link, L);
    return s;
  }
  if (p.kind == Par::Kind::Initial) {
    (p.rate ? s.qd0 : s.q0)[p.coordinate] += h;
    return s;
  }
  LinkInputs& in = s.inputs[static_cast<std::size_t>(p.link)];
  Torque* tq = p.input == Par::Input::TorquePhi ? &in.torque_phi : p.input == Par::Input::TorquePsi ? &in.torque_psi : nullptr;
  Signal& sig = tq ? tq->signal : p.input == Par::Input::AxialForce ? in.axial_force : in.delta_length;
  switch (p.field) {
    case Par::Field::Offset: sig.offset += h; break;
    case Par::Field::Amplitude: sig.amplitude += h; break;
    case Par::Field::Omega: sig.omega += h; break;
    case Par::Field::Phase: sig.phase += h; break;
    case Par::Field::Kp: tq->kp += h; break;
    case Par::Field::Kd: tq->kd += h; break;
  }
  return s;
}

exodyn::sim::SimulationOptions tight(double t_end) {
  exodyn::sim::SimulationOptions o;
  o.t_end = t_end;
  o.dt_out = t_end / 4;
  o.rtol = 1e-11;
  o.atol = 1e-13;
  return o;
}

/// The sensitivity right-hand side of `sens` against the central difference of the plain
/// right-hand side of systems built at p ± h: `rhsAt(p, dp, t, y, f)` evaluates f of a system
/// built with p moved by dp (shares none of the sensitivity code). Along random directions at
/// random states near (q0, q̇0) (generator seeded with `seed`), at t = t0 + k dt, k = 0…3;
/// every parameter's error below 1e-6 of the difference's size.
template <typename RhsAt>
void checkSensitivityRhs(exodyn::sim::Sensitivity& sens, exodyn::sim::SimulationSystem& sys,
                         const std::vector<Par>& params, const Eigen::VectorXd& q0, const Eigen::VectorXd& qd0,
                         unsigned seed, double t0, double dt, RhsAt rhsAt) {
  const int ns = sys.nstate(), np = static_cast<int>(params.size());
  std::mt19937 gen(seed);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  for (int trial = 0; trial < 4; ++trial) {
    const double t = t0 + dt * trial;
    std::vector<double> y(static_cast<std::size_t>(ns)), S(static_cast<std::size_t>(ns * np)),
        Sdot(static_cast<std::size_t>(ns * np));
    Eigen::VectorXd q = q0, qd = qd0;
    for (int k = 0; k < q.size(); ++k) {
      q[k] += 0.05 * U(gen);
      qd[k] += 0.2 * U(gen);
    }
    sys.packState(q, qd, y.data());
    for (double& v : S) v = U(gen);
    REQUIRE(sens.sensitivityRhs(t, y.data(), S.data(), Sdot.data()));
    for (int j = 0; j < np; ++j) {
      // Total derivative of f(t, y + ε s_j; p + ε e_j): systems at p ± h, states y ± h s_j.
      const double h = 1e-6;
      std::vector<double> fp(static_cast<std::size_t>(ns)), fm(static_cast<std::size_t>(ns)), yp = y, ym = y;
      const Par& p = params[static_cast<std::size_t>(j)];
      const double* s = S.data() + j * ns;
      // An initial-condition parameter leaves f alone; its direction is s_j alone.
      for (int k = 0; k < ns; ++k) {
        yp[static_cast<std::size_t>(k)] += h * s[k];
        ym[static_cast<std::size_t>(k)] -= h * s[k];
      }
      const double dp = p.kind == Par::Kind::Initial ? 0.0 : h;
      REQUIRE(rhsAt(p, dp, t, yp.data(), fp.data()));
      REQUIRE(rhsAt(p, -dp, t, ym.data(), fm.data()));
      double scale = 1.0, err = 0.0;
      for (int k = 0; k < ns; ++k) {
        const double fd = (fp[static_cast<std::size_t>(k)] - fm[static_cast<std::size_t>(k)]) / (2 * h);
        scale = std::max(scale, std::abs(fd));
        err = std::max(err, std::abs(fd - Sdot[static_cast<std::size_t>(j * ns + k)]));
      }
      INFO("parameter " << p.name << " at t = " << t << ": error " << err << " of " << scale);
      CHECK(err / scale < 1e-6);
    }
  }
}


}  // namespace

TEST_CASE("sensitivity right-hand side against finite differences of the right-hand side", "[sim][sensitivity]") {
  // Variants: a prescribed length (the constrained O(n) factor), none (the plain O(n)
  // factor), the dense path of the system; each with both evaluations of the sensitivity
  // right-hand side (Sensitivity::Evaluation).
  const int variant = GENERATE(0, 1, 2);
  const auto evaluation = GENERATE(exodyn::sim::Sensitivity::Evaluation::Directional,
                                   exodyn::sim::Sensitivity::Evaluation::Dense);
  const int setup = variant == 1 ? 1 : 0;
  const Setup base = makeSetup(setup);
  exodyn::sim::Simulator sim(base.model, base.inputs, tight(1.0));
  if (variant == 2) sim.system().useDense(true);
  const std::vector<Par> params = parameters(sim.system().model(), setup);
  exodyn::sim::Sensitivity sens(sim, params);
  sens.setEvaluation(evaluation);
  INFO("variant " << variant << ", evaluation " << static_cast<int>(evaluation));
  auto& sys = sim.system();
  checkSensitivityRhs(sens, sys, params, base.q0, base.qd0, 3, 0.3, 0.5,
                      [&](const Par& p, double dp, double t, const double* y, double* f) {
                        const Setup sp = perturbed(p, dp, setup);
                        exodyn::sim::SimulationSystem a(sp.model, sp.inputs);
                        return a.rhs(t, y, f);
                      });
}

TEST_CASE("sensitivities of a run against finite differences of two runs", "[sim][sensitivity]") {
  // The default (the sensitivities outside CVODES' error test) and with them in it.
  const bool error_control = GENERATE(false, true);
  const auto corrector = GENERATE(exodyn::sim::Sensitivity::Corrector::Staggered,
                                  exodyn::sim::Sensitivity::Corrector::Simultaneous);
  const Setup base = makeSetup();
  const double t_end = 0.6;
  exodyn::sim::Simulator sim(base.model, base.inputs, tight(t_end));
  const std::vector<Par> params = parameters(sim.system().model());
  exodyn::sim::Sensitivity sens(sim, params, error_control);
  sens.setCorrector(corrector);
  sim.setHooks(&sens);
  INFO("error control " << error_control << ", corrector " << static_cast<int>(corrector));
  Eigen::MatrixXd dq_end, dqd_end;
  const auto res = sim.run(base.q0, base.qd0, [&](const exodyn::sim::SimulationSample&) {
    dq_end = sens.dq();
    dqd_end = sens.dqd();
    return true;
  });
  REQUIRE(res.status == exodyn::sim::SimulationStatus::Completed);
  for (std::size_t j = 0; j < params.size(); ++j) {
    const Par& p = params[j];
    // FD steps: 1e-4 relative for the state and W_in (the runs' rtol 1e-11 makes their
    // noise ~1e-7 of it); 1e-3 for the positive work W⁺, whose quadrature of max(P, 0) is
    // first order where P changes sign (a step-size-dependent error that the difference
    // of two runs with different steps divides by 2h).
    const double scale = p.kind == Par::Kind::Link && p.parameter == kStiffness ? sim.system().model().link(0).stiffness : 1.0;
    struct Ends {
      Eigen::VectorXd q, qd;
      double work = 0;
      std::vector<exodyn::sim::ActuatorWork> aw;
    };
    auto runAt = [&](double h) {
      Ends e;
      const Setup s = perturbed(p, h);
      exodyn::sim::Simulator other(s.model, s.inputs, tight(t_end));
      const auto r = other.run(s.q0, s.qd0, [&](const exodyn::sim::SimulationSample& x) {
        e.q = x.system.q();
        e.qd = x.system.qd();
        return true;
      });
      REQUIRE(r.status == exodyn::sim::SimulationStatus::Completed);
      e.work = r.work_in;
      e.aw = r.work;
      return e;
    };
    INFO("parameter " << p.name);
    const Eigen::Index c = static_cast<Eigen::Index>(j);
    {
      const double h = 1e-4 * scale;
      const Ends a = runAt(h), b = runAt(-h);
      const Eigen::VectorXd fd_q = (a.q - b.q) / (2 * h), fd_qd = (a.qd - b.qd) / (2 * h);
      CHECK((fd_q - dq_end.col(c)).norm() <= 1e-4 * std::max(1.0, fd_q.norm()));
      CHECK((fd_qd - dqd_end.col(c)).norm() <= 2e-4 * std::max(1.0, fd_qd.norm()));
      const double fd_w = (a.work - b.work) / (2 * h);
      CHECK(std::abs(fd_w - sens.dWorkIn()[c]) <= 1e-5 * std::max(1.0, std::abs(fd_w)));
      for (std::size_t k = 0; k < a.aw.size(); ++k) {  // the net work of each actuator: smooth
        const double net = (a.aw[k].positive + a.aw[k].negative - b.aw[k].positive - b.aw[k].negative) / (2 * h);
        const Eigen::Index r = static_cast<Eigen::Index>(k);
        INFO("actuator " << a.aw[k].name);
        CHECK(std::abs(net - sens.dPositiveWork()(r, c) - sens.dNegativeWork()(r, c)) <= 1e-5 * std::max(1.0, std::abs(net)));
      }
    }
    {
      // W⁺ alone: its quadrature is first order in the step on a step where P changes sign
      // (§8.2), in the sensitivity run and in the two runs of the difference alike. Without
      // error control the sensitivity run takes the plain run's steps, about twice as long
      // as with it (bench_sensitivity: 3 669 against 7 033), and the two estimates differ
      // up to 16 % (n1 on M_phi_2): 20 % there, 10 % with error control as before.
      const double tol = error_control ? 0.1 : 0.2;
      const double h = 1e-3 * scale;
      const Ends a = runAt(h), b = runAt(-h);
      for (std::size_t k = 0; k < a.aw.size(); ++k) {
        const double fp = (a.aw[k].positive - b.aw[k].positive) / (2 * h);
        INFO("actuator " << a.aw[k].name);
        CHECK(std::abs(fp - sens.dPositiveWork()(static_cast<Eigen::Index>(k), c)) <= tol * std::max(0.1, std::abs(fp)));
      }
    }
  }
}

TEST_CASE("the directional and the dense evaluation give the same run", "[sim][sensitivity]") {
  // The work metrics' derivatives at the quadrature nodes take δF_p of the prescribed length
  // from the directional solve's residual (Evaluation::Directional) or from the full
  // matrices (Dense): the two runs must agree to the integration's noise, with the
  // sensitivities in the error test and out of it.
  const bool error_control = GENERATE(true, false);
  const Setup base = makeSetup();
  struct Out {
    Eigen::MatrixXd dq;
    Eigen::VectorXd dw;
    Eigen::MatrixXd dpos, dneg;
  };
  auto runWith = [&](exodyn::sim::Sensitivity::Evaluation e) {
    exodyn::sim::Simulator sim(base.model, base.inputs, tight(0.6));
    exodyn::sim::Sensitivity sens(sim, parameters(sim.system().model()), error_control);
    sens.setEvaluation(e);
    sim.setHooks(&sens);
    Out o;
    const auto res = sim.run(base.q0, base.qd0, [&](const exodyn::sim::SimulationSample&) {
      o.dq = sens.dq();
      return true;
    });
    REQUIRE(res.status == exodyn::sim::SimulationStatus::Completed);
    o.dw = sens.dWorkIn();
    o.dpos = sens.dPositiveWork();
    o.dneg = sens.dNegativeWork();
    return o;
  };
  const Out a = runWith(exodyn::sim::Sensitivity::Evaluation::Directional);
  const Out b = runWith(exodyn::sim::Sensitivity::Evaluation::Dense);
  INFO("error control " << error_control);
  CHECK((a.dq - b.dq).norm() <= 1e-7 * std::max(1.0, b.dq.norm()));
  CHECK((a.dw - b.dw).norm() <= 1e-7 * std::max(1.0, b.dw.norm()));
  CHECK((a.dpos + a.dneg - b.dpos - b.dneg).norm() <= 1e-7 * std::max(1.0, (b.dpos + b.dneg).norm()));
  // W⁺ and W⁻ apart: with the sensitivities in the error test the two runs' steps differ by
  // rounding, hence their quadrature nodes, and the node-by-node split of max(P, 0) is first
  // order on a step where P changes sign (§8.2): 1e-3 there; the same steps without it.
  const double split = error_control ? 1e-3 : 1e-7;
  CHECK((a.dpos - b.dpos).norm() <= split * std::max(1.0, b.dpos.norm()));
  CHECK((a.dneg - b.dneg).norm() <= split * std::max(1.0, b.dneg.norm()));
}

namespace {

/// A rotation by `angle` about the unit vector along `axis`.
Eigen::Matrix3d rotation(double angle, const Eigen::Vector3d& axis) {
  return Eigen::AngleAxisd(angle, axis.normalized()).toRotationMatrix();
}

/// A three-link chain with joints, joint motors and external forces (docs/model.md §12):
/// link 1 an oblique Cardan joint with a sine motor on axis 1 and a PD motor (sine
/// reference) on axis 2, elastic; link 2 a hinge with a PD motor, its length prescribed;
/// link 3 the chart's joint with a constant motor on axis 2, elastic; an external force with
/// a sine, a constant and a table component on link 3, and a periodic cubic table force on
/// link 2 in a rotated frame. Built independently of sensitivity.hpp.
struct JointSetup {
  exodyn::Model model;
  std::vector<LinkInputs> inputs;
  exodyn::Joints joints;
  std::vector<exodyn::ExternalForce> external;
  Eigen::VectorXd q0, qd0;
};

JointSetup makeJointSetup() {
  JointSetup s;
  s.model = exotest::makeModel(exotest::chainParents(3), 5);
  s.joints = exodyn::Joints(s.model);
  const Eigen::Matrix3d R0 = rotation(0.35, Eigen::Vector3d(1.0, 2.0, -0.5));
  s.joints.setJoint(0, exodyn::Joint::cardan(R0 * Eigen::Vector3d::UnitZ(), R0 * -Eigen::Vector3d::UnitY(),
                                             R0 * Eigen::Vector3d::UnitX()));
  const Eigen::Matrix3d R1 = rotation(0.25, Eigen::Vector3d(-1.0, 0.5, 1.0));
  s.joints.setJoint(1, exodyn::Joint::hinge(R1 * Eigen::Vector3d::UnitZ(), R1 * Eigen::Vector3d::UnitX()));
  s.inputs.resize(3);
  s.inputs[0].joint_motor[0] = Torque::open(Signal::sine(0.5, 2.0, 3.0, 0.2));
  s.inputs[0].joint_motor[1] = Torque::pd(Signal::sine(0.1, 0.2, 2.0, 0.3), 15.0, 1.0);
  s.inputs[1].length_mode = exodyn::LengthMode::Prescribed;
  s.inputs[1].delta_length = Signal::sine(0.0, 0.01, 4.0, -0.6);
  s.inputs[1].joint_motor[0] = Torque::pd(Signal::constant(0.2), 10.0, 0.5);
  s.inputs[2].joint_motor[1] = Torque::open(Signal::constant(0.7));
  exodyn::ExternalForce a;
  a.link = 2;
  a.at = 0.6;
  a.force[0] = Signal::sine(1.0, 3.0, 5.0, 0.4);
  a.force[1] = Signal::constant(-2.0);
  a.force[2] = Signal::fromTable(std::make_shared<exodyn::Table>(
      std::vector<double>{0.0, 0.3, 0.7, 1.2, 3.0}, std::vector<double>{0.0, 4.0, -1.0, 2.5, 2.5},
      exodyn::Table::Interpolation::Linear, false));
  exodyn::ExternalForce b;
  b.link = 1;
  b.at = 0.3;
  b.force[1] = Signal::fromTable(std::make_shared<exodyn::Table>(
      std::vector<double>{0.0, 0.4, 0.9, 1.5}, std::vector<double>{1.0, -3.0, 2.0, 1.0},
      exodyn::Table::Interpolation::Cubic, true));
  b.frame = rotation(0.7, Eigen::Vector3d(0.2, -1.0, 0.4));
  s.external = {a, b};
  const auto st = exotest::randomState(s.model, 11);
  s.q0 = st.q;
  s.qd0 = 0.3 * st.qd;
  for (int i = 0; i < 3; ++i) {
    s.q0[s.model.idxPsi(i)] *= 0.5;
    s.q0[s.model.idxLength(i)] = s.model.link(i).rest_length * 1.001;
  }
  return s;
}

std::vector<Par> jointParameters(const exodyn::Model& m) {
  using I = Par::Input;
  using F = Par::Field;
  return {Par::signal(0, I::JointMotor1, F::Amplitude, "tau1_1 amplitude"),
          Par::signal(0, I::JointMotor1, F::Omega, "tau1_1 omega"),
          Par::signal(0, I::JointMotor2, F::Kp, "tau2_1 kp"),
          Par::signal(0, I::JointMotor2, F::Phase, "tau2_1 reference phase"),
          Par::signal(0, I::JointMotor2, F::Offset, "tau2_1 reference offset"),
          Par::signal(1, I::JointMotor1, F::Kd, "tau1_2 kd"),
          Par::signal(1, I::DeltaLength, F::Amplitude, "dl_A"),
          Par::linkParameter(1, kRestLength, "l0_2"),
          Par::linkParameter(2, kMass, "m3"),
          Par::linkParameter(0, kStiffness, "k1"),
          Par::initial(m.idxPsi(0), false, "psi1_0"),
          Par::initial(m.idxPhi(2), true, "dphi3_0")};
}

/// The joint setup with parameter p moved by h.
JointSetup perturbedJoint(const Par& p, double h) {
  JointSetup s = makeJointSetup();
  if (p.kind == Par::Kind::Link) {
    exodyn::Link L = s.model.link(p.link);
    double* v[] = {&L.mass, &L.inertia, &L.com_ratio, &L.rest_length, &L.stiffness, &L.damping};
    *v[static_cast<int>(p.parameter)] += h;
    s.model.setLink(p.link, L);
    return s;
  }
  if (p.kind == Par::Kind::Initial) {
    (p.rate ? s.qd0 : s.q0)[p.coordinate] += h;
    return s;
  }
  LinkInputs& in = s.inputs[static_cast<std::size_t>(p.link)];
  Torque* tq = p.input == Par::Input::JointMotor1   ? &in.joint_motor[0]
               : p.input == Par::Input::JointMotor2 ? &in.joint_motor[1]
                                                    : nullptr;
  Signal& sig = tq ? tq->signal : in.delta_length;
  switch (p.field) {
    case Par::Field::Offset: sig.offset += h; break;
    case Par::Field::Amplitude: sig.amplitude += h; break;
    case Par::Field::Omega: sig.omega += h; break;
    case Par::Field::Phase: sig.phase += h; break;
    case Par::Field::Kp: tq->kp += h; break;
    case Par::Field::Kd: tq->kd += h; break;
  }
  return s;
}

exodyn::sim::Simulator jointSimulator(const JointSetup& s, const exodyn::sim::SimulationOptions& o) {
  return exodyn::sim::Simulator(s.model, s.inputs, s.joints, s.external, o);
}

}  // namespace

TEST_CASE("sensitivity right-hand side with joint motors and external forces against finite differences",
          "[sim][sensitivity]") {
  // The δQ of T1 and X1 (sim/input_derivatives.hpp) and the motors' direct ∂τ/∂p enter the
  // sensitivity right-hand side; the central difference of the plain right-hand side of
  // systems built at p ± h shares none of that code.
  const JointSetup base = makeJointSetup();
  exodyn::sim::Simulator sim = jointSimulator(base, tight(1.0));
  const std::vector<Par> params = jointParameters(sim.system().model());
  exodyn::sim::Sensitivity sens(sim, params);
  auto& sys = sim.system();
  REQUIRE(sys.hasMotors());
  checkSensitivityRhs(sens, sys, params, base.q0, base.qd0, 5, 0.2, 0.45,
                      [&](const Par& p, double dp, double t, const double* y, double* f) {
                        const JointSetup sp = perturbedJoint(p, dp);
                        exodyn::sim::SimulationSystem a(sp.model, sp.inputs, sp.joints, sp.external);
                        return a.rhs(t, y, f);
                      });
}

TEST_CASE("joint motors' and external forces' dQ: the dual number against central differences of T1 and X1",
          "[sim][sensitivity]") {
  // JointInputDerivatives alone, along random directions (δq, δq̇) at random states, against
  // the central difference of the system's own generalized forces beyond the absolute
  // inputs (Q − Q_in: what its rhs adds for the motors and forces) and of their powers.
  const JointSetup base = makeJointSetup();
  exodyn::sim::SimulationSystem sys(base.model, base.inputs, base.joints, base.external);
  exodyn::sim::SimulationSystem other(base.model, base.inputs, base.joints, base.external);
  exodyn::sim::JointInputDerivatives jd(sys);
  REQUIRE(jd.active());
  const int nq = sys.model().nq(), ns = sys.nstate();
  std::mt19937 gen(9);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  for (int trial = 0; trial < 6; ++trial) {
    const double t = 0.1 + 0.37 * trial;
    Eigen::VectorXd q = base.q0, qd = base.qd0, dq(nq), dqd(nq);
    for (int k = 0; k < nq; ++k) {
      q[k] += 0.1 * U(gen);
      qd[k] += 0.5 * U(gen);
      dq[k] = U(gen);
      dqd[k] = U(gen);
    }
    // Imposed lengths follow their signal in the plain system: no direction on those rows.
    for (int i : sys.prescribedLinks()) dq[sys.model().idxLength(i)] = dqd[sys.model().idxLength(i)] = 0.0;
    std::vector<double> y(static_cast<std::size_t>(ns)), scratch(static_cast<std::size_t>(ns));
    sys.packState(q, qd, y.data());
    REQUIRE(sys.powersAt(t, y.data(), scratch.data()));
    jd.evaluate(t, dq, dqd);
    const double h = 1e-6;
    auto at = [&](double e, Eigen::VectorXd& Qx, Eigen::VectorXd& P) {
      Eigen::VectorXd qe = q + e * dq, qde = qd + e * dqd;
      std::vector<double> ye(static_cast<std::size_t>(ns));
      other.packState(qe, qde, ye.data());
      REQUIRE(other.powersAt(t, ye.data(), scratch.data()));
      // The absolute-coordinate inputs (none here) are 0: Q is the motors' and forces'.
      Qx = other.Q();
      P = other.actuatorPowers();
    };
    Eigen::VectorXd Qp, Qm, Pp, Pm;
    at(h, Qp, Pp);
    at(-h, Qm, Pm);
    const Eigen::VectorXd fd = (Qp - Qm) / (2 * h), fdP = (Pp - Pm) / (2 * h);
    INFO("t = " << t << ": dQ " << jd.dQ().transpose() << "\nfd " << fd.transpose());
    CHECK((jd.dQ() - fd).norm() <= 1e-7 * std::max(1.0, fd.norm()));
    for (std::size_t a = 0; a < sys.actuators().size(); ++a) {
      const auto& act = sys.actuators()[a];
      if (act.kind != exodyn::sim::Actuator::Kind::JointMotor && act.kind != exodyn::sim::Actuator::Kind::ExternalForce)
        continue;
      INFO("actuator " << act.name);
      CHECK(jd.powerDerivative(act) == Approx(fdP[static_cast<Eigen::Index>(a)]).epsilon(1e-7).margin(1e-7));
    }
  }
}

TEST_CASE("sensitivities of a run with joint motors and external forces against finite differences of two runs",
          "[sim][sensitivity]") {
  const JointSetup base = makeJointSetup();
  const double t_end = 0.5;
  using Method = exodyn::sim::SimulationOptions::Method;
  // BDF, and Adams with the fixed-point sensitivity corrector (a subset of the parameters).
  for (Method method : {Method::BDF, Method::Adams}) {
    exodyn::sim::SimulationOptions opt = tight(t_end);
    opt.method = method;
    exodyn::sim::Simulator sim = jointSimulator(base, opt);
    std::vector<Par> params = jointParameters(sim.system().model());
    if (method == Method::Adams) params = {params[0], params[2], params[7], params[10]};
    exodyn::sim::Sensitivity sens(sim, params);
    sim.setHooks(&sens);
    Eigen::MatrixXd dq_end, dqd_end;
    const auto res = sim.run(base.q0, base.qd0, [&](const exodyn::sim::SimulationSample&) {
      dq_end = sens.dq();
      dqd_end = sens.dqd();
      return true;
    });
    INFO("method " << exodyn::sim::integrationMethodName(method) << ": " << res.message);
    REQUIRE(res.status == exodyn::sim::SimulationStatus::Completed);
    REQUIRE(res.stats.method == method);
    for (std::size_t j = 0; j < params.size(); ++j) {
      const Par& p = params[j];
      const double scale = p.kind == Par::Kind::Link && p.parameter == kStiffness ? base.model.link(0).stiffness : 1.0;
      const double h = 1e-4 * scale;
      struct Ends {
        Eigen::VectorXd q, qd;
        double work = 0;
        std::vector<exodyn::sim::ActuatorWork> aw;
      };
      auto runAt = [&](double e) {
        Ends out;
        const JointSetup s = perturbedJoint(p, e);
        exodyn::sim::Simulator other = jointSimulator(s, opt);
        const auto r = other.run(s.q0, s.qd0, [&](const exodyn::sim::SimulationSample& x) {
          out.q = x.system.q();
          out.qd = x.system.qd();
          return true;
        });
        REQUIRE(r.status == exodyn::sim::SimulationStatus::Completed);
        out.work = r.work_in;
        out.aw = r.work;
        return out;
      };
      INFO("parameter " << p.name);
      const Eigen::Index c = static_cast<Eigen::Index>(j);
      const Ends a = runAt(h), b = runAt(-h);
      const Eigen::VectorXd fd_q = (a.q - b.q) / (2 * h), fd_qd = (a.qd - b.qd) / (2 * h);
      CHECK((fd_q - dq_end.col(c)).norm() <= 1e-4 * std::max(1.0, fd_q.norm()));
      CHECK((fd_qd - dqd_end.col(c)).norm() <= 2e-4 * std::max(1.0, fd_qd.norm()));
      const double fd_w = (a.work - b.work) / (2 * h);
      CHECK(std::abs(fd_w - sens.dWorkIn()[c]) <= 1e-5 * std::max(1.0, std::abs(fd_w)));
      for (std::size_t k = 0; k < a.aw.size(); ++k) {  // the net work of each actuator
        const double net = (a.aw[k].positive + a.aw[k].negative - b.aw[k].positive - b.aw[k].negative) / (2 * h);
        const Eigen::Index r = static_cast<Eigen::Index>(k);
        INFO("actuator " << a.aw[k].name);
        CHECK(std::abs(net - sens.dPositiveWork()(r, c) - sens.dNegativeWork()(r, c)) <=
              1e-5 * std::max(1.0, std::abs(net)));
      }
    }
  }
}

TEST_CASE("sensitivities refuse what they cannot carry", "[sim][sensitivity]") {
  const Setup base = makeSetup();
  exodyn::sim::Simulator sim(base.model, base.inputs, tight(1.0));
  using exodyn::sim::Sensitivity;
  // The axial force of a prescribed link, a table's field, PD gains of an open-loop torque.
  CHECK_THROWS_WITH(Sensitivity(sim, {Par::signal(1, Par::Input::AxialForce, Par::Field::Amplitude, "x")}),
                    Catch::Contains("imposed"));
  CHECK_THROWS_WITH(Sensitivity(sim, {Par::signal(0, Par::Input::TorquePhi, Par::Field::Kp, "x")}),
                    Catch::Contains("not a PD motor"));
  CHECK_THROWS_WITH(Sensitivity(sim, {Par::signal(1, Par::Input::TorquePsi, Par::Field::Amplitude, "x")}),
                    Catch::Contains("not a sine"));
  CHECK_THROWS_WITH(Sensitivity(sim, {Par::initial(base.model.idxLength(1), false, "x")}),
                    Catch::Contains("imposed"));
  // Joint motors: the second axis of a hinge, an axis without a motor, a constant motor's
  // sine field, a PD gain of an open-loop motor.
  const JointSetup js = makeJointSetup();
  exodyn::sim::Simulator with_motors = jointSimulator(js, tight(1.0));
  CHECK_THROWS_WITH(Sensitivity(with_motors, {Par::signal(1, Par::Input::JointMotor2, Par::Field::Kp, "x")}),
                    Catch::Contains("hinge"));
  CHECK_THROWS_WITH(Sensitivity(with_motors, {Par::signal(2, Par::Input::JointMotor1, Par::Field::Amplitude, "x")}),
                    Catch::Contains("no motor on that axis"));
  CHECK_THROWS_WITH(Sensitivity(with_motors, {Par::signal(2, Par::Input::JointMotor2, Par::Field::Amplitude, "x")}),
                    Catch::Contains("not a sine"));
  CHECK_THROWS_WITH(Sensitivity(with_motors, {Par::signal(0, Par::Input::JointMotor1, Par::Field::Kd, "x")}),
                    Catch::Contains("not a PD motor"));
  // ERK (ARKODE) has no forward sensitivities: the run fails with a message naming bdf.
  exodyn::sim::SimulationOptions erk = tight(0.1);
  erk.method = exodyn::sim::SimulationOptions::Method::ERK;
  exodyn::sim::Simulator sim_erk(base.model, base.inputs, erk);
  Sensitivity sens_erk(sim_erk, {Par::linkParameter(0, kMass, "m")});
  sim_erk.setHooks(&sens_erk);
  const auto r = sim_erk.run(base.q0, base.qd0, [](const exodyn::sim::SimulationSample&) { return true; });
  CHECK(r.status != exodyn::sim::SimulationStatus::Completed);
  CHECK_THAT(r.message, Catch::Contains("erk has no forward sensitivities: use method bdf"));
}
