// validate()'s O(n) regularity check (docs/model.md §9, the scaled pivot test) against the
// dense eigenvalue test it replaced, and models too large for a dense M (issue 11).
#include <catch2/catch.hpp>

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include <exodyn/dynamics.hpp>
#include <exodyn/validate.hpp>

#include "test_support.hpp"

namespace {
using exotest::makeLink;

/// The former check (dense, O(n³)): the smallest eigenvalue of D^-1/2 M D^-1/2 (D = diag M)
/// at validate()'s generic pose `pose`, and the links its eigenvector involves.
double denseMinEigen(const exodyn::Model& model, int pose, std::vector<int>* involved) {
  exodyn::Data data(model, exodyn::DenseWorkspace::Eager);
  const int n = model.nlinks();
  Eigen::VectorXd q(3 * n);
  for (int i = 0; i < n; ++i) {
    q[model.idxPhi(i)] = 0.37 + (0.91 + 0.4 * pose) * i;
    q[model.idxPsi(i)] = 0.21 + 0.13 * ((i + 2 * pose) % 5) - 0.9 * pose;
    q[model.idxLength(i)] = model.link(i).rest_length;
  }
  const Eigen::MatrixXd M = exodyn::massMatrix(model, data, q);
  Eigen::VectorXd d = M.diagonal();
  for (int k = 0; k < d.size(); ++k) {
    if (!(d[k] > 0)) return 0.0;
    d[k] = 1.0 / std::sqrt(d[k]);
  }
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(d.asDiagonal() * M * d.asDiagonal());
  if (involved) {
    involved->clear();
    const Eigen::VectorXd v = es.eigenvectors().col(0);
    for (int i = 0; i < n; ++i)
      if (std::abs(v[model.idxPhi(i)]) + std::abs(v[model.idxPsi(i)]) + std::abs(v[model.idxLength(i)]) > 1e-6)
        involved->push_back(i);
  }
  return es.eigenvalues()[0];
}

bool singularMessage(const std::vector<exodyn::ModelIssue>& issues) {
  for (const auto& is : issues)
    if (is.kind == exodyn::ModelIssue::Kind::Singular) return true;
  return false;
}

/// Random trees whose links often have com_ratio 0 or 1 and inertia 0: many are singular.
exodyn::Model degenerateModel(std::mt19937& rng, int n) {
  std::uniform_real_distribution<double> U(0.1, 2.0);
  std::uniform_int_distribution<int> pick(0, 3);
  exodyn::Model m;
  for (int i = 0; i < n; ++i) {
    const int parent = i == 0 || pick(rng) == 0 ? exodyn::kBase : std::uniform_int_distribution<int>(0, i - 1)(rng);
    const double ratio = pick(rng) == 0 ? 0.0 : pick(rng) == 0 ? 1.0 : U(rng) / 2;
    const double inertia = pick(rng) < 2 ? 0.0 : 0.01 * U(rng);
    m.addLink(makeLink("L" + std::to_string(i + 1), parent, U(rng), inertia, ratio, U(rng)));
  }
  return m;
}
}  // namespace

TEST_CASE("validate: the O(n) pivot test gives the dense eigenvalue test's verdicts", "[validate]") {
  std::mt19937 rng(11);
  int singular = 0, regular = 0;
  for (int trial = 0; trial < 400; ++trial) {
    const exodyn::Model m = degenerateModel(rng, 1 + trial % 7);
    bool leaf_zero = false;  // validate's first test (μ_ii = 0) answers these alone
    for (int i = 0; i < m.nlinks(); ++i) leaf_zero = leaf_zero || !(m.muDiag(i) > 0);
    if (leaf_zero) continue;
    std::vector<int> dense_links, pivot_links;
    const bool dense = denseMinEigen(m, 0, nullptr) < 1e-10 && denseMinEigen(m, 1, &dense_links) < 1e-10;
    const bool pivot = exodyn::detail::scaledMinPivot(m, 0, 1e-10, nullptr) < 1e-10 &&
                       exodyn::detail::scaledMinPivot(m, 1, 1e-10, &pivot_links) < 1e-10;
    INFO("trial " << trial);
    REQUIRE(dense == pivot);
    CHECK(singularMessage(exodyn::validate(m)) == dense);
    (dense ? singular : regular) += 1;
    // The pivot test names one null motion; the eigenvector may mix several (then it names
    // more links): every link named is one the dense test names.
    if (dense)
      for (int i : pivot_links) CHECK(std::find(dense_links.begin(), dense_links.end(), i) != dense_links.end());
  }
  CHECK(singular > 20);
  CHECK(regular > 20);
}

TEST_CASE("validate: the null motion's links in the message", "[validate]") {
  exodyn::Model m;  // a massless, inertia-free middle link carrying a point mass
  m.addLink(makeLink("hip", exodyn::kBase, 5, 0.1, 0.4, 0.4));
  m.addLink(makeLink("knee", 0, 1, 0.0, 0.0, 0.3));
  m.addLink(makeLink("toe", 1, 1, 0.0, 1.0, 0.2));
  const auto issues = exodyn::validate(m);
  REQUIRE(issues.size() == 1);
  CHECK(issues[0].message ==
        "the mass matrix is singular in every pose (a motion of link 2 'knee', link 3 'toe' moves no "
        "mass: check com_ratio 0 together with inertia 0)");
  exodyn::Model two;  // test_validate's root case
  two.addLink(makeLink("a", exodyn::kBase, 1, 0.0, 0.0, 0.5));
  two.addLink(makeLink("b", 0, 1, 0.0, 1.0, 0.5));
  REQUIRE(exodyn::validate(two).size() == 1);
  CHECK(exodyn::validate(two)[0].message.find("a motion of link 1 'a', link 2 'b' moves no mass") !=
        std::string::npos);
}

TEST_CASE("validate: 1000-link chains, regular and with a singular leaf", "[validate][large]") {
  const exodyn::Model chain = exotest::makeModel(exotest::chainParents(1000), 5);
  CHECK(exodyn::validate(chain).empty());
  // A leaf with com_ratio 0: no axial inertia (the μ_ii test).
  exodyn::Model leaf = chain;
  leaf.addLink(makeLink("tip", 999, 1, 0.01, 0.0, 0.2));
  const auto a = exodyn::validate(leaf);
  REQUIRE(a.size() == 1);
  CHECK(a[0].link == 1000);
  CHECK(a[0].field == "com_ratio");
  // A leaf pair without inertia hanging from the chain's end: the pivot test finds it.
  exodyn::Model pair = chain;
  pair.addLink(makeLink("ankle", 999, 1, 0.0, 0.0, 0.2));
  pair.addLink(makeLink("toe", 1000, 1, 0.0, 1.0, 0.1));
  const auto b = exodyn::validate(pair);
  REQUIRE(b.size() == 1);
  CHECK(b[0].link == -1);
  CHECK(b[0].message.find("a motion of link 1001 'ankle', link 1002 'toe' moves no mass") !=
        std::string::npos);
}

TEST_CASE("Data: no dense workspace for a large model until a dense algorithm runs", "[data][large]") {
  const exodyn::Model model = exotest::makeModel(exotest::chainParents(10000), 6);
  exodyn::Data data(model);  // ≈ 7 MB; a dense M and its factor would be ≈ 14 GB
  CHECK(data.M.size() == 0);
  CHECK_FALSE(data.hasDense(model));
  const auto s = exotest::randomState(model, 6);
  exodyn::forwardDynamicsRecursive(model, data, s.q, s.qd, s.Q);
  exodyn::inverseDynamics(model, data, s.q, s.qd, s.qdd);
  CHECK(data.mass_factor_info == Eigen::Success);
  CHECK(data.M.size() == 0);
  CHECK(exodyn::validate(model).empty());

  // Small models keep the dense workspace from the constructor; on demand sizes it at the
  // first dense call, with the same result as an eager one.
  const exodyn::Model small = exotest::makeModel(exotest::chainParents(4), 7);
  exodyn::Data eager(small), lazy(small, exodyn::DenseWorkspace::OnDemand);
  CHECK(eager.M.rows() == small.nq());
  CHECK(lazy.M.size() == 0);
  const auto t = exotest::randomState(small, 7);
  exodyn::forwardDynamics(small, eager, t.q, t.qd, t.Q);
  exodyn::forwardDynamics(small, lazy, t.q, t.qd, t.Q);
  CHECK(lazy.hasDense(small));
  CHECK(lazy.M == eager.M);
  CHECK(lazy.qdd == eager.qdd);
  CHECK(lazy.llt.info() == Eigen::Success);
}
