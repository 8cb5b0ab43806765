// No heap allocation in the hot path (issue 5): every algorithm, and the simulator's
// right-hand side, after setup. Counted by replacing the global operator new in this test
// binary (the counter is only armed between start() and stop()).
#include <catch2/catch.hpp>

#include <atomic>
#include <cstdlib>
#include <new>

#include "exodyn/inverse_motion.hpp"
#include "exodyn/sim/input_derivatives.hpp"
#include "exodyn/sim/sensitivity.hpp"
#include "exodyn/sim/system.hpp"
#include "test_support.hpp"

namespace {
std::atomic<bool> g_armed{false};
std::atomic<long> g_allocations{0};

struct Counting {
  Counting() {
    g_allocations = 0;
    g_armed = true;
  }
  long stop() {
    g_armed = false;
    return g_allocations.load();
  }
};
}  // namespace

void* operator new(std::size_t size) {
  if (g_armed) ++g_allocations;
  if (void* p = std::malloc(size ? size : 1)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t size) { return operator new(size); }
// The nothrow forms too: otherwise a sanitizer's own nothrow new (Catch2 uses it) is paired
// with this file's delete, which ASan reports as alloc-dealloc-mismatch.
void* operator new(std::size_t size, const std::nothrow_t&) noexcept {
  try {
    return operator new(size);
  } catch (...) {
    return nullptr;
  }
}
void* operator new[](std::size_t size, const std::nothrow_t& tag) noexcept {
  return operator new(size, tag);
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }

TEST_CASE("the allocation counter counts", "[allocations]") {
  Counting c;
  auto* v = new std::vector<int>(10);
  const long n = c.stop();
  delete v;
  CHECK(n >= 2);
}

TEST_CASE("no allocation in the algorithms after setup", "[allocations]") {
  for (const auto& parents : {exotest::chainParents(3), exotest::chainParents(12),
                              std::vector<int>{-1, 0, 1, 2, 0, 4, 5, 0, 7, 8, 7, 10},
                              exotest::chainParents(100)}) {
    const auto model = exotest::makeModel(parents, 2);
    exodyn::Data data(model);
    const auto s = exotest::randomState(model, 2);
    Eigen::MatrixXd J(3, model.nq());
    Eigen::VectorXd x(model.nq());
    exodyn::VelocityMatricesTpl<double> V(model);
    Counting c;
    exodyn::massMatrix(model, data, s.q);
    exodyn::coriolis(model, data, s.q, s.qd);
    exodyn::gravity(model, data, s.q);
    exodyn::elastic(model, data, s.q);
    exodyn::damping(model, data, s.qd);
    exodyn::bias(model, data, s.q, s.qd);
    exodyn::inverseDynamics(model, data, s.q, s.qd, s.qdd);
    exodyn::forwardDynamics(model, data, s.q, s.qd, s.Q);
    exodyn::forwardDynamicsRecursive(model, data, s.q, s.qd, s.Q);
    exodyn::factorMass(model, data);
    exodyn::solveMass(model, data, s.Q, x);
    exodyn::forwardKinematics(model, data, s.q, s.qd);
    exodyn::distalJacobian(model, data, model.nlinks() - 1, J);
    exodyn::velocityMatrices(model, data, s.q, V);
    const double E = exodyn::kineticEnergy(model, data, s.q, s.qd) + exodyn::potentialEnergy(model, data, s.q);
    const long n = c.stop();
    INFO(parents.size() << " links");
    CHECK(n == 0);
    CHECK(std::isfinite(E));
  }
}

TEST_CASE("no allocation in the O(n) paths at 1000 links", "[allocations]") {
  const auto model = exotest::makeModel(exotest::chainParents(1000), 3);
  exodyn::Data data(model);
  const auto s = exotest::randomState(model, 3);
  Counting c;
  exodyn::forwardDynamicsRecursive(model, data, s.q, s.qd, s.Q);
  exodyn::inverseDynamics(model, data, s.q, s.qd, s.qdd);
  exodyn::bias(model, data, s.q, s.qd);
  CHECK(c.stop() == 0);
}

TEST_CASE("no allocation in the simulator's right-hand side after setup", "[allocations][simulation]") {
  const auto model = exotest::makeModel({-1, 0, 1, 0, 3}, 4);
  std::vector<exodyn::LinkInputs> in(5);
  in[0].torque_psi = exodyn::Torque::pd(exodyn::Signal::sine(0.1, 0.2, 2.0, 0.0), 30.0, 2.0);
  in[1].length_mode = exodyn::LengthMode::Prescribed;
  in[1].delta_length = exodyn::Signal::sine(0.0, 0.01, 5.0, 0.0);
  in[2].axial_force = exodyn::Signal::sine(0.0, 3.0, 5.0, 0.0);
  in[4].length_mode = exodyn::LengthMode::Prescribed;
  in[4].delta_length = exodyn::Signal::sine(0.0, 0.02, 3.0, 0.0);
  for (bool dense : {false, true}) {
    exodyn::sim::SimulationSystem sys(model, in);
    sys.useDense(dense);
    const auto s = exotest::randomState(model, 4);
    std::vector<double> y(static_cast<std::size_t>(sys.nstate())), yd(y.size());
    sys.packState(s.q, s.qd, y.data());
    Counting c;
    bool ok = true;
    for (int k = 0; k < 10; ++k) {
      ok = ok && sys.rhs(0.01 * k, y.data(), yd.data());
      sys.actuatorOutputs();
    }
    const double e = sys.kinetic() + sys.potential() + sys.dissipation();
    const long n = c.stop();
    CHECK(ok);
    CHECK(n == 0);
    CHECK(std::isfinite(e));
  }
}

TEST_CASE("an on-demand dense workspace allocates at the first dense call only", "[allocations]") {
  const auto model = exotest::makeModel(exotest::chainParents(200), 5);  // above kDenseEagerLinks
  exodyn::Data data(model);
  const auto s = exotest::randomState(model, 5);
  {
    Counting c;  // the O(n) algorithms never size the dense workspace
    exodyn::forwardDynamicsRecursive(model, data, s.q, s.qd, s.Q);
    exodyn::inverseDynamics(model, data, s.q, s.qd, s.qdd);
    exodyn::bias(model, data, s.q, s.qd);
    CHECK(c.stop() == 0);
    CHECK(data.M.size() == 0);
  }
  exodyn::massMatrix(model, data, s.q);  // the first dense call sizes M
  REQUIRE(data.hasDense(model));
  Counting c;
  exodyn::massMatrix(model, data, s.q);
  exodyn::computeAllTerms(model, data, s.q, s.qd);
  CHECK(c.stop() == 0);
}

TEST_CASE("no allocation in MotionInverse::compute for independent actuators", "[allocations][inverse]") {
  const auto model = exotest::makeModel({-1, 0, 1}, 6);
  exodyn::Joints joints(model);
  joints.setJoint(0, exodyn::Joint::hip(exodyn::Side::Left));
  joints.setJoint(1, exodyn::Joint::knee());
  using A = exodyn::MotionActuator;
  std::vector<A> acts = {{A::Kind::JointMotor, 0, 0}, {A::Kind::JointMotor, 0, 1}, {A::Kind::JointMotor, 1, 0},
                         {A::Kind::TorquePhi, 2, 0}, {A::Kind::AxialForce, 1, 0}, {A::Kind::PrescribedLength, 2, 0}};
  exodyn::ExternalForce f;
  f.link = 2;
  f.force[2] = exodyn::Signal::sine(10.0, 5.0, 3.0, 0.0);
  exodyn::MotionInverse inv(model, joints, acts, {f}, {false, false, true});
  const auto s = exotest::randomState(model, 7);
  const Eigen::VectorXd qdd = Eigen::VectorXd::Constant(model.nq(), 0.3);
  inv.compute(0.0, s.q, s.qd, qdd);  // warm-up
  Counting c;
  for (int k = 0; k < 10; ++k) inv.compute(0.01 * k, s.q, s.qd, qdd);
  CHECK(c.stop() == 0);
  CHECK(inv.efforts().allFinite());
}

TEST_CASE("no allocation in the derivatives after setup (issue #13)", "[allocations][derivatives]") {
  for (const auto& parents : {exotest::chainParents(5), std::vector<int>{-1, 0, 1, 0, 3, -1}}) {
    const auto model = exotest::makeModel(parents, 4);
    exodyn::Data data(model);
    exodyn::DerivativeData dd(model);
    const auto s = exotest::randomState(model, 9);
    Counting c;
    exodyn::computeInverseDynamicsDerivatives(model, data, dd, s.q, s.qd, s.qdd);
    exodyn::computeForwardDynamicsDerivatives(model, data, dd, s.q, s.qd, s.Q);
    exodyn::computeForwardDynamicsDerivatives(model, data, dd, s.q, s.qd, s.Q, true);
    exodyn::computeRegressor(model, data, dd, s.q, s.qd, s.qdd);
    exodyn::computeInverseDynamicsParameterDerivatives(model, data, dd, s.q, s.qd, s.qdd);
    exodyn::computeForwardDynamicsParameterDerivatives(model, data, dd, s.q, s.qd, s.Q);
    CHECK(c.stop() == 0);
    CHECK(dd.ddq_dq.allFinite());
    CHECK(dd.ddq_dp.allFinite());
  }
}

TEST_CASE("no allocation in the sensitivity right-hand side after setup (issue #13)", "[allocations][sensitivity]") {
  // Both evaluations (sim/sensitivity.hpp), the system on its O(n) and its dense path:
  // after a first call (which sizes nothing, but warms what might), none allocates.
  const auto model = exotest::makeModel({-1, 0, 1, 0, 3}, 4);
  std::vector<exodyn::LinkInputs> in(5);
  in[0].torque_psi = exodyn::Torque::pd(exodyn::Signal::sine(0.1, 0.2, 2.0, 0.0), 30.0, 2.0);
  in[1].length_mode = exodyn::LengthMode::Prescribed;
  in[1].delta_length = exodyn::Signal::sine(0.0, 0.01, 5.0, 0.0);
  in[2].axial_force = exodyn::Signal::sine(0.0, 3.0, 5.0, 0.0);
  using Par = exodyn::sim::SensitivityParameter;
  using Evaluation = exodyn::sim::Sensitivity::Evaluation;
  for (bool dense : {false, true})
    for (Evaluation e : {Evaluation::Directional, Evaluation::Dense}) {
      exodyn::sim::SimulationOptions o;
      exodyn::sim::Simulator sim(model, in, o);
      sim.system().useDense(dense);
      exodyn::sim::Sensitivity sens(sim, {Par::linkParameter(2, exodyn::rules::kStiffness, "k"),
                                          Par::signal(1, Par::Input::DeltaLength, Par::Field::Amplitude, "A"),
                                          Par::signal(0, Par::Input::TorquePsi, Par::Field::Kp, "kp")});
      sens.setEvaluation(e);
      auto& sys = sim.system();
      const auto s = exotest::randomState(model, 4);
      const int ns = sys.nstate();
      std::vector<double> y(static_cast<std::size_t>(ns)), S(static_cast<std::size_t>(3 * ns), 0.1),
          Sd(S.size());
      sys.packState(s.q, s.qd, y.data());
      bool ok = sens.sensitivityRhs(0.0, y.data(), S.data(), Sd.data());
      Counting c;
      for (int k = 1; k < 10; ++k) ok = ok && sens.sensitivityRhs(0.01 * (k / 2), y.data(), S.data(), Sd.data());
      const long n = c.stop();
      INFO("dense system " << dense << ", evaluation " << static_cast<int>(e));
      CHECK(ok);
      CHECK(n == 0);
    }
}

TEST_CASE("no allocation in the joint motors' and external forces' derivatives (issue #13)",
          "[allocations][sensitivity]") {
  // sim/input_derivatives.hpp: the dual number's derivative part has a fixed size.
  const auto model = exotest::makeModel(exotest::chainParents(3), 5);
  std::vector<exodyn::LinkInputs> in(3);
  in[0].joint_motor[0] = exodyn::Torque::open(exodyn::Signal::sine(0.5, 2.0, 3.0, 0.2));
  in[0].joint_motor[1] = exodyn::Torque::pd(exodyn::Signal::sine(0.1, 0.2, 2.0, 0.3), 15.0, 1.0);
  in[2].joint_motor[1] = exodyn::Torque::open(exodyn::Signal::constant(0.7));
  exodyn::ExternalForce f;
  f.link = 2;
  f.at = 0.6;
  f.force[0] = exodyn::Signal::sine(1.0, 3.0, 5.0, 0.4);
  exodyn::sim::SimulationSystem sys(model, in, exodyn::Joints(model), {f});
  exodyn::sim::JointInputDerivatives jd(sys);
  const auto s = exotest::randomState(model, 4);
  std::vector<double> y(static_cast<std::size_t>(sys.nstate())), yd(y.size());
  sys.packState(s.q, s.qd, y.data());
  REQUIRE(sys.rhs(0.1, y.data(), yd.data()));
  const Eigen::VectorXd dq = s.qdd, dqd = s.Q;
  Counting c;
  double acc = 0.0;
  for (int k = 0; k < 5; ++k) {
    jd.evaluate(0.1, dq, dqd, 0, 0, 1.0);
    acc += jd.dQ().sum() + jd.powerDerivative(sys.actuators()[0]);
  }
  CHECK(c.stop() == 0);
  CHECK(std::isfinite(acc));
}
