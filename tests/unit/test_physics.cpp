// Physical properties of the closed-form terms (issue 2, tests).
#include <catch2/catch.hpp>

#include <Eigen/Eigenvalues>

#include <cmath>

#include "test_support.hpp"

using exotest::closeRel;

namespace {
const std::vector<std::vector<int>> kTopologies = {
    {-1}, {-1, 0}, {-1, 0, 1}, {-1, 0, 1, 2, 3, 4}, {-1, 0, 1, 0, 3}, {-1, 0, 0, 2, 0, 4},
    {-1, 0, 1, -1, 3, 4}};
}

TEST_CASE("M is symmetric positive definite away from cos psi = 0", "[physics]") {
  unsigned seed = 100;
  for (const auto& parents : kTopologies)
    for (int rep = 0; rep < 5; ++rep) {
      const auto model = exotest::makeModel(parents, ++seed);
      exodyn::Data data(model);
      const auto s = exotest::randomState(model, seed);
      const Eigen::MatrixXd M = exodyn::massMatrix(model, data, s.q);
      CHECK((M - M.transpose()).lpNorm<Eigen::Infinity>() == 0.0);
      Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(M);
      CHECK(es.eigenvalues().minCoeff() > 0.0);
    }
}

TEST_CASE("M is singular exactly where cos psi = 0", "[physics]") {
  const auto model = exotest::makeModel({-1, 0, 1}, 3);
  exodyn::Data data(model);
  auto s = exotest::randomState(model, 3);
  s.q[model.idxPsi(1)] = -M_PI / 2;  // link 2 along the vertical: its φ row vanishes
  const Eigen::MatrixXd M = exodyn::massMatrix(model, data, s.q);
  CHECK(M.row(model.idxPhi(1)).lpNorm<Eigen::Infinity>() < 1e-15);
}

TEST_CASE("T = 1/2 qd' M qd (energy from kinematics vs element rules)", "[physics]") {
  unsigned seed = 200;
  for (const auto& parents : kTopologies) {
    const auto model = exotest::makeModel(parents, ++seed);
    exodyn::Data data(model);
    const auto s = exotest::randomState(model, seed);
    const Eigen::MatrixXd M = exodyn::massMatrix(model, data, s.q);
    CHECK(exodyn::kineticEnergy(model, data, s.q, s.qd) ==
          Approx(0.5 * s.qd.dot(M * s.qd)).epsilon(1e-13));
  }
}

TEST_CASE("T is invariant under a common rotation about the vertical", "[physics]") {
  unsigned seed = 300;
  for (const auto& parents : kTopologies) {
    const auto model = exotest::makeModel(parents, ++seed);
    exodyn::Data data(model);
    const auto s = exotest::randomState(model, seed);
    const double T0 = exodyn::kineticEnergy(model, data, s.q, s.qd);
    const double V0 = exodyn::potentialEnergy(model, data, s.q);
    const Eigen::MatrixXd M0 = exodyn::massMatrix(model, data, s.q);
    for (double alpha : {0.3, -1.7, 3.0}) {
      Eigen::VectorXd q = s.q;
      q.head(model.nlinks()).array() += alpha;
      CHECK(exodyn::kineticEnergy(model, data, q, s.qd) == Approx(T0).epsilon(1e-13));
      // With vertical gravity V does not change either, and M is invariant elementwise.
      CHECK(exodyn::potentialEnergy(model, data, q) == Approx(V0).epsilon(1e-13));
      CHECK(closeRel(exodyn::massMatrix(model, data, q), M0, 1e-13));
      // So ∂/∂α of the Lagrangian vanishes: the φ rows of gravity sum to zero.
      CHECK(std::abs(exodyn::gravity(model, data, q).head(model.nlinks()).sum()) < 1e-12);
    }
  }
}

TEST_CASE("inverse and forward dynamics are inverse to each other", "[physics][dynamics]") {
  unsigned seed = 400;
  for (const auto& parents : kTopologies) {
    const auto model = exotest::makeModel(parents, ++seed);
    exodyn::Data data(model);
    const auto s = exotest::randomState(model, seed);
    const Eigen::VectorXd tau = exodyn::inverseDynamics(model, data, s.q, s.qd, s.qdd);
    // The O(n) inverse dynamics equals the dense M q̈ + h.
    const Eigen::MatrixXd M = exodyn::massMatrix(model, data, s.q);
    const Eigen::VectorXd h = exodyn::bias(model, data, s.q, s.qd);
    CHECK(closeRel(tau, Eigen::VectorXd(M * s.qdd + h), 1e-13));
    const Eigen::VectorXd qdd = exodyn::forwardDynamics(model, data, s.q, s.qd, tau);
    CHECK(closeRel(qdd, s.qdd, 1e-10));
  }
}

TEST_CASE("coriolis vanishes at rest and is quadratic in the rates", "[physics]") {
  const auto model = exotest::makeModel({-1, 0, 1, 0, 3}, 5);
  exodyn::Data data(model);
  const auto s = exotest::randomState(model, 5);
  CHECK(exodyn::coriolis(model, data, s.q, Eigen::VectorXd::Zero(model.nq())).norm() == 0.0);
  const Eigen::VectorXd c1 = exodyn::coriolis(model, data, s.q, s.qd);
  const Eigen::VectorXd c3 = exodyn::coriolis(model, data, s.q, Eigen::VectorXd(3.0 * s.qd));
  CHECK(closeRel(c3, Eigen::VectorXd(9.0 * c1), 1e-13));
}

TEST_CASE("float, fixed-size and dynamic-size models agree", "[scalar]") {
  const auto model = exotest::makeModel({-1, 0, 1}, 8);
  exodyn::Data data(model);
  const auto s = exotest::randomState(model, 8);
  const Eigen::VectorXd qdd = exodyn::forwardDynamics(model, data, s.q, s.qd, s.Q);

  exodyn::ModelTpl<double, 3> fixed;
  for (const auto& L : model.links()) fixed.addLink(L);
  exodyn::DataTpl<double, 3> fdata(fixed);
  const Eigen::Matrix<double, 9, 1> q9 = s.q, qd9 = s.qd, Q9 = s.Q;
  CHECK(closeRel(exodyn::forwardDynamics(fixed, fdata, q9, qd9, Q9), qdd, 1e-12));
  CHECK(closeRel(exodyn::inverseDynamics(fixed, fdata, q9, qd9, Eigen::Matrix<double, 9, 1>(qdd)),
                 s.Q, 1e-11));

  const auto fmodel = model.cast<float>();
  exodyn::DataTpl<float> fd(fmodel);
  const Eigen::VectorXf qddf = exodyn::forwardDynamics(fmodel, fd, s.q.cast<float>(),
                                                       s.qd.cast<float>(), s.Q.cast<float>());
  CHECK(closeRel(qddf.cast<double>(), qdd, 1e-3));
}

TEST_CASE("the paper's matrix form (D, E, G, H, F) reproduces coriolis", "[matrix_form]") {
  unsigned seed = 500;
  for (const auto& parents : kTopologies) {
    const auto model = exotest::makeModel(parents, ++seed);
    exodyn::Data data(model);
    const auto s = exotest::randomState(model, seed);
    exodyn::VelocityMatricesTpl<double> V(model);
    exodyn::velocityMatrices(model, data, s.q, V);
    const Eigen::VectorXd c = exodyn::coriolis(model, data, s.q, s.qd);
    CHECK(closeRel(V.apply(model, s.qd), c, 1e-13));
    // Each matrix alone is the coefficient of its rate product: isolate with unit rates.
    const int n = model.nlinks();
    for (int j = 0; j < n; ++j) {
      Eigen::VectorXd qd = Eigen::VectorXd::Zero(3 * n);
      qd[model.idxPhi(j)] = 1.0;
      CHECK(closeRel(exodyn::coriolis(model, data, s.q, qd), Eigen::VectorXd(V.D.col(j)), 1e-13, 1e-12));
      qd.setZero();
      qd[model.idxPsi(j)] = 1.0;
      CHECK(closeRel(exodyn::coriolis(model, data, s.q, qd), Eigen::VectorXd(V.E.col(j)), 1e-13, 1e-12));
      qd.setZero();
      qd[model.idxLength(j)] = 1.0;  // no l̇² terms
      CHECK(exodyn::coriolis(model, data, s.q, qd).norm() == 0.0);
    }
  }
}
