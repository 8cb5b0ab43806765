// Analytic derivatives of the dynamics (issue #13; docs/model.md §14, rules D1–D6), checked
// two independent ways: forward-mode automatic differentiation (Eigen::AutoDiffScalar)
// through the existing templated inverseDynamics / forwardDynamicsRecursive (none of the
// derivative code), to 1e-9 relative; and central finite differences of the double
// functions, to their own error bound (Richardson estimate of the truncation error plus
// rounding). On chains, trees and forests, at random states and near the chart's pole
// (|cos ψ| ~ 1e-2).
#include <catch2/catch.hpp>

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <unsupported/Eigen/AutoDiff>

#include <cmath>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "exodyn/derivatives.hpp"
#include "test_support.hpp"

namespace {

using AD = Eigen::AutoDiffScalar<Eigen::VectorXd>;
using ADVector = Eigen::Matrix<AD, Eigen::Dynamic, 1>;
using exotest::relErr;
using exodyn::rules::LinkParameter;

constexpr double kAdTolerance = 1e-9;

/// x as AD variables number offset … offset + size − 1 of K.
ADVector seeded(const Eigen::VectorXd& x, int K, int offset) {
  ADVector a(x.size());
  for (int k = 0; k < x.size(); ++k) a[k] = AD(x[k], K, offset + k);
  return a;
}

/// x as AD constants with K zero derivatives (dynamic-size derivatives mix only when their
/// sizes agree inside longer expressions).
ADVector constant(const Eigen::VectorXd& x, int K) {
  ADVector a(x.size());
  for (int k = 0; k < x.size(); ++k) a[k] = AD(x[k], Eigen::VectorXd::Zero(K));
  return a;
}

/// The derivatives of y (rows) with respect to the K variables (columns); an AD value with
/// no derivatives (a constant) gives a zero row.
Eigen::MatrixXd jacobianOf(const ADVector& y, int K) {
  Eigen::MatrixXd J = Eigen::MatrixXd::Zero(y.size(), K);
  for (int r = 0; r < y.size(); ++r)
    if (y[r].derivatives().size() == K) J.row(r) = y[r].derivatives().transpose();
  return J;
}

/// Central differences of f at x, column by column, with the error bound of each entry:
/// |D(h) − D(2h)| (the truncation error of D(h) is a third of it, to leading order) plus a
/// rounding term 100 ε max|f| / h.
struct FiniteDifference {
  Eigen::MatrixXd D, bound;
};
FiniteDifference centralDifference(const std::function<Eigen::VectorXd(const Eigen::VectorXd&)>& f,
                                   const Eigen::VectorXd& x, double rel_step = 1e-5) {
  const Eigen::VectorXd f0 = f(x);
  FiniteDifference r{Eigen::MatrixXd(f0.size(), x.size()), Eigen::MatrixXd(f0.size(), x.size())};
  const double eps = std::numeric_limits<double>::epsilon();
  for (int k = 0; k < x.size(); ++k) {
    const double h = rel_step * (1.0 + std::abs(x[k]));
    auto diff = [&](double step) {
      Eigen::VectorXd xp = x, xm = x;
      xp[k] += step;
      xm[k] -= step;
      return Eigen::VectorXd((f(xp) - f(xm)) / (2.0 * step));
    };
    const Eigen::VectorXd d1 = diff(h), d2 = diff(2.0 * h);
    r.D.col(k) = d1;
    r.bound.col(k) = (d1 - d2).cwiseAbs().array() + 100.0 * eps * f0.cwiseAbs().maxCoeff() / h;
  }
  return r;
}

/// Every entry of a within the finite-difference bound of fd.
bool withinBound(const Eigen::MatrixXd& a, const FiniteDifference& fd) {
  return ((a - fd.D).cwiseAbs().array() <= fd.bound.array()).all();
}
double worstBoundRatio(const Eigen::MatrixXd& a, const FiniteDifference& fd) {
  return ((a - fd.D).cwiseAbs().array() / fd.bound.array()).maxCoeff();
}

/// The models of the tests: a chain, a tree (a pelvis with two legs and a torso) and a
/// forest (two legs from O), with springs, dampers, inertias; gravity not along an axis.
struct Case {
  std::string name;
  exodyn::Model model;
};
std::vector<Case> cases() {
  std::vector<Case> c;
  c.push_back({"chain", exotest::makeModel(exotest::chainParents(4), 3)});
  c.push_back({"tree", exotest::makeModel({-1, 0, 1, 0, 3, 0}, 4)});
  c.push_back({"forest", exotest::makeModel({-1, 0, -1, 2, 3}, 5)});
  // Subtrees that are not contiguous in the link order (link 2's is {2, 4, 6}, link 3's {3,
  // 5}): the forward derivatives' solve skips columns by ranges [i, last descendant].
  c.push_back({"interleaved tree", exotest::makeModel({-1, 0, 0, 1, 2, 3, 2}, 6)});
  for (Case& k : c) k.model.setGravity(Eigen::Vector3d(1.3, -2.1, -9.5));
  return c;
}

/// Random states; the last one near the chart's pole: ψ_i = ±(π/2 − 0.01), |cos ψ_i| ≈ 1e-2.
std::vector<exotest::State> states(const exodyn::Model& model) {
  std::vector<exotest::State> s = {exotest::randomState(model, 11), exotest::randomState(model, 12)};
  exotest::State near = exotest::randomState(model, 13);
  for (int i = 0; i < model.nlinks(); ++i) near.q[model.idxPsi(i)] = (i % 2 ? -1.0 : 1.0) * (M_PI / 2 - 0.01);
  s.push_back(near);
  return s;
}

/// A model whose link parameters are taken from p (kind-major, parameterIndex order).
template <typename Scalar>
exodyn::ModelTpl<Scalar> withParameters(const exodyn::Model& model, const Eigen::Matrix<Scalar, Eigen::Dynamic, 1>& p) {
  exodyn::ModelTpl<Scalar> m = model.cast<Scalar>();
  for (int k = 0; k < model.nlinks(); ++k) {
    auto L = m.link(k);
    L.mass = p[exodyn::parameterIndex(model, k, exodyn::rules::kMass)];
    L.inertia = p[exodyn::parameterIndex(model, k, exodyn::rules::kInertia)];
    L.com_ratio = p[exodyn::parameterIndex(model, k, exodyn::rules::kComRatio)];
    L.rest_length = p[exodyn::parameterIndex(model, k, exodyn::rules::kRestLength)];
    L.stiffness = p[exodyn::parameterIndex(model, k, exodyn::rules::kStiffness)];
    L.damping = p[exodyn::parameterIndex(model, k, exodyn::rules::kDamping)];
    m.setLink(k, L);
  }
  return m;
}
Eigen::VectorXd parametersOf(const exodyn::Model& model) {
  Eigen::VectorXd p(exodyn::rules::kLinkParameters * model.nlinks());
  for (int k = 0; k < model.nlinks(); ++k) {
    const auto& L = model.link(k);
    p[exodyn::parameterIndex(model, k, exodyn::rules::kMass)] = L.mass;
    p[exodyn::parameterIndex(model, k, exodyn::rules::kInertia)] = L.inertia;
    p[exodyn::parameterIndex(model, k, exodyn::rules::kComRatio)] = L.com_ratio;
    p[exodyn::parameterIndex(model, k, exodyn::rules::kRestLength)] = L.rest_length;
    p[exodyn::parameterIndex(model, k, exodyn::rules::kStiffness)] = L.stiffness;
    p[exodyn::parameterIndex(model, k, exodyn::rules::kDamping)] = L.damping;
  }
  return p;
}

Eigen::VectorXd inverseOf(const exodyn::Model& model, const Eigen::VectorXd& q, const Eigen::VectorXd& qd,
                          const Eigen::VectorXd& qdd) {
  exodyn::Data d(model);
  return exodyn::inverseDynamics(model, d, q, qd, qdd);
}
Eigen::VectorXd forwardOf(const exodyn::Model& model, const Eigen::VectorXd& q, const Eigen::VectorXd& qd,
                          const Eigen::VectorXd& Q) {
  exodyn::Data d(model);
  return exodyn::forwardDynamicsRecursive(model, d, q, qd, Q);
}

/// f(model, data, dd, state) for every case and state, with a fresh workspace per case.
template <typename F>
void forEachCaseAndState(const F& f) {
  for (const Case& c : cases()) {
    exodyn::Data data(c.model);
    exodyn::DerivativeData dd(c.model);
    int k = 0;
    for (const exotest::State& s : states(c.model)) {
      INFO(c.name << ", state " << k++);
      f(c.model, data, dd, s);
    }
  }
}

#define CHECK_AD(name, analytic, reference)                                              \
  do {                                                                                   \
    INFO(name << " AD rel err " << relErr(analytic, reference));                         \
    CHECK(relErr(analytic, reference) <= kAdTolerance);                                  \
  } while (0)
#define CHECK_FD(name, analytic, fd)                                                     \
  do {                                                                                   \
    INFO(name << " |error| / FD bound, worst " << worstBoundRatio(analytic, fd));        \
    CHECK(withinBound(analytic, fd));                                                    \
  } while (0)

}  // namespace

TEST_CASE("derivatives: inverse dynamics against AutoDiff and finite differences", "[derivatives]") {
  forEachCaseAndState([](const exodyn::Model& model, exodyn::Data& data, exodyn::DerivativeData& dd,
                         const exotest::State& s) {
      const int nq = model.nq();
      exodyn::computeInverseDynamicsDerivatives(model, data, dd, s.q, s.qd, s.qdd);
      const Eigen::VectorXd tau = data.tau;
      const Eigen::MatrixXd M = data.M;
      CHECK(relErr(tau, inverseOf(model, s.q, s.qd, s.qdd)) <= 1e-14);
      // AutoDiff over (q, q̇, q̈) through inverseDynamics<AD>.
      const auto ma = model.cast<AD>();
      exodyn::DataTpl<AD> da(ma);
      const int K = 3 * nq;
      const ADVector Qa = exodyn::inverseDynamics(ma, da, seeded(s.q, K, 0), seeded(s.qd, K, nq), seeded(s.qdd, K, 2 * nq));
      const Eigen::MatrixXd J = jacobianOf(Qa, K);
      CHECK_AD("dtau_dq", dd.dtau_dq, J.leftCols(nq));
      CHECK_AD("dtau_dv", dd.dtau_dv, J.middleCols(nq, nq));
      CHECK_AD("M", M, J.rightCols(nq));
      // Central differences.
      const auto fq = centralDifference([&](const Eigen::VectorXd& x) { return inverseOf(model, x, s.qd, s.qdd); }, s.q);
      const auto fv = centralDifference([&](const Eigen::VectorXd& x) { return inverseOf(model, s.q, x, s.qdd); }, s.qd);
      CHECK_FD("dtau_dq", dd.dtau_dq, fq);
      CHECK_FD("dtau_dv", dd.dtau_dv, fv);
  });
}

TEST_CASE("derivatives: forward dynamics against AutoDiff and finite differences", "[derivatives]") {
  forEachCaseAndState([](const exodyn::Model& model, exodyn::Data& data, exodyn::DerivativeData& dd,
                         const exotest::State& s) {
      const int nq = model.nq();
      REQUIRE(exodyn::computeForwardDynamicsDerivatives(model, data, dd, s.q, s.qd, s.Q, true) == Eigen::Success);
      CHECK(relErr(data.qdd, forwardOf(model, s.q, s.qd, s.Q)) <= 1e-14);
      const auto ma = model.cast<AD>();
      exodyn::DataTpl<AD> da(ma);
      const int K = 3 * nq;
      const ADVector qdd = exodyn::forwardDynamicsRecursive(ma, da, seeded(s.q, K, 0), seeded(s.qd, K, nq), seeded(s.Q, K, 2 * nq));
      const Eigen::MatrixXd J = jacobianOf(qdd, K);
      CHECK_AD("ddq_dq", dd.ddq_dq, J.leftCols(nq));
      CHECK_AD("ddq_dv", dd.ddq_dv, J.middleCols(nq, nq));
      CHECK_AD("Minv", dd.Minv, J.rightCols(nq));
      const auto fq = centralDifference([&](const Eigen::VectorXd& x) { return forwardOf(model, x, s.qd, s.Q); }, s.q);
      const auto fv = centralDifference([&](const Eigen::VectorXd& x) { return forwardOf(model, s.q, x, s.Q); }, s.qd);
      const auto fQ = centralDifference([&](const Eigen::VectorXd& x) { return forwardOf(model, s.q, s.qd, x); }, s.Q);
      CHECK_FD("ddq_dq", dd.ddq_dq, fq);
      CHECK_FD("ddq_dv", dd.ddq_dv, fv);
      CHECK_FD("Minv", dd.Minv, fQ);
      // Without M⁻¹: the same derivatives, and Minv untouched.
      dd.Minv.setConstant(7.0);
      const Eigen::MatrixXd dq = dd.ddq_dq, dv = dd.ddq_dv;
      exodyn::computeForwardDynamicsDerivatives(model, data, dd, s.q, s.qd, s.Q);
      CHECK(dd.ddq_dq == dq);
      CHECK(dd.ddq_dv == dv);
      CHECK((dd.Minv.array() == 7.0).all());
  });
}

TEST_CASE("derivatives: forward = -M^-1 times inverse (dense, independent of the O(n) solve)", "[derivatives]") {
  for (const Case& c : cases()) {
    const exodyn::Model& model = c.model;
    exodyn::Data data(model);
    exodyn::DerivativeData fwd(model), inv(model);
    const exotest::State s = exotest::randomState(model, 21);
    exodyn::computeForwardDynamicsDerivatives(model, data, fwd, s.q, s.qd, s.Q, true);
    const Eigen::VectorXd qdd = data.qdd;
    exodyn::computeInverseDynamicsDerivatives(model, data, inv, s.q, s.qd, qdd);
    const Eigen::LLT<Eigen::MatrixXd> llt(data.M);
    INFO(c.name);
    CHECK(relErr(fwd.ddq_dq, Eigen::MatrixXd(-llt.solve(inv.dtau_dq))) <= 1e-11);
    CHECK(relErr(fwd.ddq_dv, Eigen::MatrixXd(-llt.solve(inv.dtau_dv))) <= 1e-11);
    CHECK(relErr(fwd.Minv, Eigen::MatrixXd(llt.solve(Eigen::MatrixXd::Identity(model.nq(), model.nq())))) <= 1e-11);
  }
}

TEST_CASE("derivatives: parameters against AutoDiff and finite differences", "[derivatives][parameters]") {
  forEachCaseAndState([](const exodyn::Model& model, exodyn::Data& data, exodyn::DerivativeData& dd,
                         const exotest::State& s) {
      const int np = exodyn::rules::kLinkParameters * model.nlinks();
      const Eigen::VectorXd p = parametersOf(model);
      // Seeded parameters: the AD model recomputes μ and γ from them (M1, M2).
      auto ma = withParameters<AD>(model, seeded(p, np, 0));
      ma.setGravity(constant(model.gravity(), np));
      exodyn::DataTpl<AD> da(ma);
      const ADVector qa = constant(s.q, np), qda = constant(s.qd, np);
      exodyn::computeInverseDynamicsParameterDerivatives(model, data, dd, s.q, s.qd, s.qdd);
      const ADVector Qa = exodyn::inverseDynamics(ma, da, qa, qda, constant(s.qdd, np));
      CHECK_AD("dtau_dp", dd.dtau_dp, jacobianOf(Qa, np));
      const auto fi = centralDifference(
          [&](const Eigen::VectorXd& x) { return inverseOf(withParameters<double>(model, x), s.q, s.qd, s.qdd); }, p);
      CHECK_FD("dtau_dp", dd.dtau_dp, fi);

      REQUIRE(exodyn::computeForwardDynamicsParameterDerivatives(model, data, dd, s.q, s.qd, s.Q) == Eigen::Success);
      const ADVector qdd = exodyn::forwardDynamicsRecursive(ma, da, qa, qda, constant(s.Q, np));
      CHECK_AD("ddq_dp", dd.ddq_dp, jacobianOf(qdd, np));
      const auto ff = centralDifference(
          [&](const Eigen::VectorXd& x) { return forwardOf(withParameters<double>(model, x), s.q, s.qd, s.Q); }, p);
      CHECK_FD("ddq_dp", dd.ddq_dp, ff);
  });
}

TEST_CASE("derivatives: the regressor, Q = Y pi", "[derivatives][regressor]") {
  for (const Case& c : cases()) {
    const exodyn::Model& model = c.model;
    exodyn::Data data(model);
    exodyn::DerivativeData dd(model);
    const Eigen::VectorXd pi = exodyn::inertialParameters(model);
    for (const exotest::State& s : states(model)) {
      INFO(c.name);
      const Eigen::MatrixXd Y = exodyn::computeRegressor(model, data, dd, s.q, s.qd, s.qdd);
      const Eigen::VectorXd tau = inverseOf(model, s.q, s.qd, s.qdd);
      CHECK(relErr(Eigen::VectorXd(Y * pi), tau) <= 1e-13);
      // Y does not depend on the parameters: another model of the same topology, Y' π' = Q'.
      exodyn::Model other = exotest::makeModel([&] {
        std::vector<int> parents;
        for (int i = 0; i < model.nlinks(); ++i) parents.push_back(model.parent(i));
        return parents;
      }(), 99);
      other.setGravity(model.gravity());
      exodyn::Data d2(other);
      exodyn::DerivativeData dd2(other);
      CHECK(relErr(exodyn::computeRegressor(other, d2, dd2, s.q, s.qd, s.qdd), Y) <= 1e-14);
      CHECK(relErr(Eigen::VectorXd(Y * exodyn::inertialParameters(other)), inverseOf(other, s.q, s.qd, s.qdd)) <= 1e-13);
    }
  }
}

TEST_CASE("derivatives: a column of dQ/dq touches only the links coupled by mu", "[derivatives]") {
  // Two legs from O (a forest): q of one leg moves no row of the other; within a leg, every
  // ancestor pair is coupled.
  const exodyn::Model model = exotest::makeModel({-1, 0, -1, 2}, 8);
  exodyn::Data data(model);
  exodyn::DerivativeData dd(model);
  const exotest::State s = exotest::randomState(model, 5);
  exodyn::computeInverseDynamicsDerivatives(model, data, dd, s.q, s.qd, s.qdd);
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) {
      const bool coupled = (i < 2) == (j < 2);
      for (int a = 0; a < 3; ++a)
        for (int b = 0; b < 3; ++b) {
          const double x = dd.dtau_dq(exodyn::detail::coordinateIndex(model, i, a),
                                      exodyn::detail::coordinateIndex(model, j, b));
          if (!coupled) CHECK(x == 0.0);
        }
    }
  CHECK(dd.dtau_dq.norm() > 0.0);
}

TEST_CASE("derivatives: singular mass matrix gives NaN and NumericalIssue", "[derivatives]") {
  const exodyn::Model model = exotest::makeModel(exotest::chainParents(2), 2);
  exodyn::Data data(model);
  exodyn::DerivativeData dd(model);
  exotest::State s = exotest::randomState(model, 3);
  s.q[model.idxPsi(1)] = M_PI / 2;  // cos ψ = 6e-17: the pivot test fails
  s.q[model.idxLength(0)] = 0.0;
  CHECK(exodyn::computeForwardDynamicsDerivatives(model, data, dd, s.q, s.qd, s.Q) == Eigen::NumericalIssue);
  CHECK(dd.ddq_dq.array().isNaN().all());
}
