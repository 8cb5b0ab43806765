// Automatic-differentiation consistency (issue 2, tests): the closed-form terms against
// Lagrange's equations evaluated by differentiating T and V (energy.hpp, computed from the
// kinematics, not from M) with Eigen's AutoDiffScalar.
#include <catch2/catch.hpp>

#include <Eigen/Core>
#include <unsupported/Eigen/AutoDiff>

#include "test_support.hpp"

namespace {

using exotest::closeRel;
using exotest::relErr;

/// Second-order AD over x = (q, q̇), K = 6n variables.
template <int K>
struct Lagrange {
  using Inner = Eigen::AutoDiffScalar<Eigen::Matrix<double, K, 1>>;
  using Outer = Eigen::AutoDiffScalar<Eigen::Matrix<Inner, K, 1>>;
  static constexpr int nq = K / 2;

  Eigen::Matrix<double, K, K> hessT;  // ∂²T/∂x²
  Eigen::Matrix<double, K, 1> gradT;  // ∂T/∂x
  Eigen::Matrix<double, nq, 1> gradV;  // ∂V/∂q

  Lagrange(const exodyn::Model& model, const Eigen::VectorXd& q, const Eigen::VectorXd& qd) {
    auto mo = model.cast<Outer>();
    exodyn::DataTpl<Outer> d(mo);
    Eigen::Matrix<Outer, Eigen::Dynamic, 1> qa(nq), qda(nq);
    for (int k = 0; k < K; ++k) {
      Outer& x = k < nq ? qa[k] : qda[k - nq];
      x.value() = Inner(k < nq ? q[k] : qd[k - nq], K, k);
      x.derivatives().setZero();
      for (int j = 0; j < K; ++j) x.derivatives()[j] = Inner(j == k ? 1.0 : 0.0);
    }
    const Outer T = exodyn::kineticEnergy(mo, d, qa, qda);
    const Outer V = exodyn::potentialEnergy(mo, d, qa);
    for (int a = 0; a < K; ++a) {
      gradT[a] = T.derivatives()[a].value();
      for (int b = 0; b < K; ++b) hessT(a, b) = T.derivatives()[a].derivatives()[b];
    }
    for (int a = 0; a < nq; ++a) gradV[a] = V.derivatives()[a].value();
  }
  // d/dt ∂T/∂q̇ − ∂T/∂q = M q̈ + coriolis with M = ∂²T/∂q̇², coriolis = (∂²T/∂q̇∂q) q̇ − ∂T/∂q.
  Eigen::MatrixXd M() const { return hessT.template bottomRightCorner<nq, nq>(); }
  Eigen::VectorXd coriolis(const Eigen::VectorXd& qd) const {
    return hessT.template bottomLeftCorner<nq, nq>() * qd - gradT.template head<nq>();
  }
};

template <int K>
void checkAgainstLagrange(const exodyn::Model& model, unsigned seed) {
  const auto s = exotest::randomState(model, seed);
  exodyn::Data data(model);

  // Gravity and elastic terms separately: ∂V/∂q of a model without springs, and of one
  // without gravity.
  exodyn::Model no_springs = model, no_gravity = model;
  for (int i = 0; i < model.nlinks(); ++i) {
    auto L = model.link(i);
    L.stiffness = 0;
    no_springs.setLink(i, L);
  }
  no_gravity.setGravity(Eigen::Vector3d::Zero());

  const Lagrange<K> lag(model, s.q, s.qd);
  const Lagrange<K> lag_g(no_springs, s.q, s.qd);
  const Lagrange<K> lag_e(no_gravity, s.q, s.qd);

  const Eigen::MatrixXd M = exodyn::massMatrix(model, data, s.q);
  INFO("M rel err " << relErr(M, lag.M()));
  CHECK(closeRel(M, lag.M(), 1e-12));
  const Eigen::VectorXd C = exodyn::coriolis(model, data, s.q, s.qd);
  INFO("coriolis rel err " << relErr(C, lag.coriolis(s.qd)));
  CHECK(closeRel(C, lag.coriolis(s.qd), 1e-12));
  const Eigen::VectorXd G = exodyn::gravity(model, data, s.q);
  CHECK(closeRel(G, lag_g.gradV, 1e-12));
  const Eigen::VectorXd E = exodyn::elastic(model, data, s.q);
  CHECK(closeRel(E, lag_e.gradV, 1e-12));
  CHECK(closeRel(Eigen::VectorXd(G + E), lag.gradV, 1e-12));
}

}  // namespace

TEST_CASE("AD: one link, M = d2T/dqd2 and Lagrange's terms", "[autodiff]") {
  for (unsigned seed = 1; seed <= 4; ++seed) checkAgainstLagrange<6>(exotest::makeModel({-1}, seed), seed);
}

TEST_CASE("AD: three-link chain", "[autodiff]") {
  for (unsigned seed = 1; seed <= 4; ++seed)
    checkAgainstLagrange<18>(exotest::makeModel(exotest::chainParents(3), seed), 10 + seed);
}

TEST_CASE("AD: four-link tree and forest", "[autodiff]") {
  checkAgainstLagrange<24>(exotest::makeModel({-1, 0, 0, 2}, 3), 21);  // branch at link 1
  checkAgainstLagrange<24>(exotest::makeModel({-1, 0, -1, 2}, 4), 22);  // two roots
}

TEST_CASE("AD: non-default gravity vector", "[autodiff]") {
  auto model = exotest::makeModel({-1, 0, 1}, 7);
  model.setGravity(Eigen::Vector3d(1.3, -2.1, -9.5));
  checkAgainstLagrange<18>(model, 31);
  model.setGravity(Eigen::Vector3d(-9.81, 0, 0));
  checkAgainstLagrange<18>(model, 32);
}

TEST_CASE("AD: power balance d(T+V)/dt = qd.(Q - damping)", "[autodiff][physics]") {
  // Along a trajectory with q̈ = forwardDynamics(q, q̇, Q), Lagrange's equations give
  // dE/dt = q̇ᵀ Q − q̇ᵀ damping(q̇). The time derivative is taken by forward-mode AD.
  using AD = Eigen::AutoDiffScalar<Eigen::Matrix<double, 1, 1>>;
  for (const auto& parents : {exotest::chainParents(4), std::vector<int>{-1, 0, 1, 0, 3}}) {
    const auto model = exotest::makeModel(parents, 5);
    exodyn::Data data(model);
    const auto s = exotest::randomState(model, 41);
    const Eigen::VectorXd qdd = exodyn::forwardDynamics(model, data, s.q, s.qd, s.Q);
    const Eigen::VectorXd D = exodyn::damping(model, data, s.qd);
    auto ma = model.cast<AD>();
    exodyn::DataTpl<AD> da(ma);
    Eigen::Matrix<AD, Eigen::Dynamic, 1> qa(model.nq()), qda(model.nq());
    for (int k = 0; k < model.nq(); ++k) {
      qa[k] = AD(s.q[k], Eigen::Matrix<double, 1, 1>(s.qd[k]));
      qda[k] = AD(s.qd[k], Eigen::Matrix<double, 1, 1>(qdd[k]));
    }
    const AD E = exodyn::kineticEnergy(ma, da, qa, qda) + exodyn::potentialEnergy(ma, da, qa);
    const double power = s.qd.dot(s.Q - D);
    INFO("dE/dt " << E.derivatives()[0] << " vs power " << power);
    CHECK(E.derivatives()[0] == Approx(power).epsilon(1e-11));
  }
}

TEST_CASE("AD: distal Jacobian and velocities", "[autodiff][kinematics]") {
  using AD = Eigen::AutoDiffScalar<Eigen::Matrix<double, 15, 1>>;
  const auto model = exotest::makeModel({-1, 0, 1, 0, 3}, 9);
  const auto s = exotest::randomState(model, 51);
  exodyn::Data data(model);
  exodyn::forwardKinematics(model, data, s.q, s.qd);
  auto ma = model.cast<AD>();
  exodyn::DataTpl<AD> da(ma);
  Eigen::Matrix<AD, Eigen::Dynamic, 1> qa(15);
  for (int k = 0; k < 15; ++k) qa[k] = AD(s.q[k], 15, k);
  exodyn::forwardKinematics(ma, da, qa);
  Eigen::MatrixXd J(3, 15);
  for (int i = 0; i < model.nlinks(); ++i) {
    exodyn::distalJacobian(model, data, i, J);
    Eigen::MatrixXd Jad(3, 15);
    for (int r = 0; r < 3; ++r) Jad.row(r) = da.distal(r, i).derivatives().transpose();
    CHECK(closeRel(J, Jad, 1e-13));
    CHECK(closeRel(Eigen::Vector3d(J * s.qd), Eigen::Vector3d(data.distal_velocity.col(i)), 1e-13));
    // COM and joint positions agree with the AD values too.
    for (int r = 0; r < 3; ++r) CHECK(da.distal(r, i).value() == Approx(data.distal(r, i)));
  }
}
