// Shared helpers of the unit tests: models used across files, tolerance checks.
#pragma once

#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "exodyn/exodyn.hpp"

namespace exotest {

/// A link with the given parameters (stiffness and damping optional).
inline exodyn::Link makeLink(const std::string& name, int parent, double m, double I, double n,
                             double l0, double k = 0.0, double c = 0.0) {
  exodyn::Link L;
  L.name = name;
  L.parent = parent;
  L.mass = m;
  L.inertia = I;
  L.com_ratio = n;
  L.rest_length = l0;
  L.stiffness = k;
  L.damping = c;
  return L;
}

/// A model from a parent list, with deterministic but varied parameters.
inline exodyn::Model makeModel(const std::vector<int>& parents, unsigned seed = 1) {
  std::mt19937 gen(seed);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  exodyn::Model model;
  for (std::size_t i = 0; i < parents.size(); ++i) {
    const double l0 = 0.3 + 0.4 * U(gen);
    const double m = 0.5 + 5.0 * U(gen);
    // Drawn one by one: the order in which function arguments are evaluated is unspecified
    // (g++ evaluates these right to left, clang left to right). This is g++'s order.
    const double c = 5.0 * U(gen), k = 1e3 * U(gen), n = 0.2 + 0.7 * U(gen);
    const double I = m * l0 * l0 / 12.0 * U(gen);
    model.addLink(makeLink("L" + std::to_string(i + 1), parents[i], m, I, n, l0, k, c));
  }
  return model;
}

inline std::vector<int> chainParents(int n) {
  std::vector<int> p(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) p[static_cast<std::size_t>(i)] = i - 1;
  return p;
}

/// A random state away from the chart's singularities: |ψ| ≤ 1.2, l within ±10 % of l0.
struct State {
  Eigen::VectorXd q, qd, qdd, Q;
};
inline State randomState(const exodyn::Model& model, unsigned seed) {
  std::mt19937 gen(seed);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  const int n = model.nlinks();
  State s;
  s.q.resize(3 * n);
  s.qd.resize(3 * n);
  s.qdd.resize(3 * n);
  s.Q.resize(3 * n);
  for (int i = 0; i < n; ++i) {
    s.q[model.idxPhi(i)] = 3.0 * U(gen);
    s.q[model.idxPsi(i)] = 1.2 * U(gen);
    s.q[model.idxLength(i)] = model.link(i).rest_length * (1.0 + 0.1 * U(gen));
  }
  for (int k = 0; k < 3 * n; ++k) {
    s.qd[k] = 2.0 * U(gen);
    s.qdd[k] = 5.0 * U(gen);
    s.Q[k] = 10.0 * U(gen);
  }
  return s;
}

/// max |a − b| ≤ rel · max(max |b|, floor): a norm-wise relative comparison.
template <typename A, typename B>
bool closeRel(const Eigen::MatrixBase<A>& a, const Eigen::MatrixBase<B>& b, double rel,
              double floor = 1e-12) {
  const double scale = std::max(b.template lpNorm<Eigen::Infinity>(), floor);
  return (a - b).template lpNorm<Eigen::Infinity>() <= rel * scale;
}

template <typename A, typename B>
double relErr(const Eigen::MatrixBase<A>& a, const Eigen::MatrixBase<B>& b, double floor = 1e-12) {
  const double scale = std::max(b.template lpNorm<Eigen::Infinity>(), floor);
  return (a - b).template lpNorm<Eigen::Infinity>() / scale;
}

}  // namespace exotest
