// The O(n) paths against the dense ones (issue 5): forward dynamics, the mass solve, and
// inverse dynamics, on chains and trees up to 200 links, to 1e-10 relative.
#include <catch2/catch.hpp>

#include "test_support.hpp"

namespace {

/// A random tree: each link's parent is uniform among the earlier links or the base.
std::vector<int> randomTree(int n, unsigned seed) {
  std::mt19937 gen(seed);
  std::vector<int> p(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) p[static_cast<std::size_t>(i)] = std::uniform_int_distribution<int>(-1, i - 1)(gen);
  return p;
}

/// Two legs and two arms on a pelvis-torso: the 12-link tree of the benchmarks.
std::vector<int> humanoid12() { return {-1, 0, 1, 2, 0, 4, 5, 0, 7, 8, 7, 10}; }

}  // namespace

TEST_CASE("O(n) forward dynamics equals the dense Cholesky path", "[recursive]") {
  std::vector<std::vector<int>> topologies = {exotest::chainParents(1), exotest::chainParents(3),
                                              exotest::chainParents(12), exotest::chainParents(50),
                                              exotest::chainParents(200), humanoid12()};
  for (int n : {5, 20, 80, 200}) topologies.push_back(randomTree(n, static_cast<unsigned>(n)));
  unsigned seed = 600;
  for (const auto& parents : topologies) {
    const auto model = exotest::makeModel(parents, ++seed);
    exodyn::Data data(model);
    const auto s = exotest::randomState(model, seed);
    const Eigen::VectorXd dense = exodyn::forwardDynamics(model, data, s.q, s.qd, s.Q);
    REQUIRE(data.llt.info() == Eigen::Success);
    const Eigen::VectorXd fast = exodyn::forwardDynamicsRecursive(model, data, s.q, s.qd, s.Q);
    REQUIRE(data.mass_factor_info == Eigen::Success);
    INFO(parents.size() << " links: rel err " << exotest::relErr(fast, dense));
    CHECK(exotest::closeRel(fast, dense, 1e-10));
    // Round trip through the O(n) inverse dynamics.
    CHECK(exotest::closeRel(exodyn::inverseDynamics(model, data, s.q, s.qd, fast), s.Q, 1e-10));
  }
}

TEST_CASE("O(n) solve with M and the dense inverse agree", "[recursive]") {
  for (const auto& parents : {exotest::chainParents(7), humanoid12(), randomTree(40, 3)}) {
    const auto model = exotest::makeModel(parents, 9);
    exodyn::Data data(model);
    const auto s = exotest::randomState(model, 9);
    const Eigen::MatrixXd M = exodyn::massMatrix(model, data, s.q);
    REQUIRE(exodyn::factorMass(model, data) == Eigen::Success);
    Eigen::VectorXd x(model.nq());
    exodyn::solveMass(model, data, s.Q, x);
    CHECK(exotest::closeRel(x, Eigen::VectorXd(M.llt().solve(s.Q)), 1e-10));
  }
}

TEST_CASE("the O(n) path at the chart's pole and for a singular model", "[recursive]") {
  // M = Bᵀ K B: at cos ψ = 0 it is B (J_i) that is singular, K stays regular, so the
  // factor succeeds and the φ acceleration of that link blows up (1 / cos ψ) — the
  // simulator's root functions stop before that (docs/simulation.md §4).
  const auto model = exotest::makeModel({-1, 0, 1}, 4);
  exodyn::Data data(model);
  auto s = exotest::randomState(model, 4);
  s.q[model.idxPsi(1)] = M_PI / 2;  // cos ψ = 6e-17 in floating point
  const Eigen::VectorXd qdd = exodyn::forwardDynamicsRecursive(model, data, s.q, s.qd, s.Q);
  CHECK((!qdd.allFinite() || qdd.cwiseAbs().maxCoeff() > 1e10));
  // A leaf with com_ratio 0 has no axial inertia: K itself is singular.
  exodyn::Model bad = model;
  auto L = bad.link(2);
  L.com_ratio = 0.0;
  bad.setLink(2, L);
  exodyn::Data bdata(bad);
  const auto t = exotest::randomState(bad, 5);
  exodyn::forwardDynamicsRecursive(bad, bdata, t.q, t.qd, t.Q);
  CHECK(bdata.mass_factor_info != Eigen::Success);
  CHECK(bdata.qdd.hasNaN());
}

TEST_CASE("O(n) forward dynamics with fixed-size types and float", "[recursive][scalar]") {
  const auto model = exotest::makeModel({-1, 0, 1}, 5);
  exodyn::Data data(model);
  const auto s = exotest::randomState(model, 5);
  const Eigen::VectorXd ref = exodyn::forwardDynamics(model, data, s.q, s.qd, s.Q);
  exodyn::ModelTpl<double, 3> fixed;
  for (const auto& L : model.links()) fixed.addLink(L);
  exodyn::DataTpl<double, 3> fdata(fixed);
  const Eigen::Matrix<double, 9, 1> q = s.q, qd = s.qd, Q = s.Q;
  CHECK(exotest::closeRel(exodyn::forwardDynamicsRecursive(fixed, fdata, q, qd, Q), ref, 1e-12));
  const auto fm = model.cast<float>();
  exodyn::DataTpl<float> fd(fm);
  const Eigen::VectorXf qf = s.q.cast<float>(), qdf = s.qd.cast<float>(), Qf = s.Q.cast<float>();
  CHECK(exotest::closeRel(exodyn::forwardDynamicsRecursive(fm, fd, qf, qdf, Qf).cast<double>(), ref, 1e-3));
}
