// exodyn — the μ-weighted sums F_i = Σ_j μ_ij X_j in O(n) (docs/model.md §5, rule N1).
#pragma once

#include <Eigen/Core>

#include "exodyn/data.hpp"
#include "exodyn/model.hpp"
#include "exodyn/rod_jacobian.hpp"

namespace exodyn {
namespace detail {

/// N1: data.mu_sum.col(i) = Σ_j μ_ij X.col(j) for a 3 × n matrix X, using the structure of μ
/// (M1, M2): μ_ii on the diagonal, γ_j for every ancestor pair (a, j), 0 across branches.
/// So F_i = μ_ii X_i + γ_i Σ_{a ∈ anc(i)} X_a + Σ_{j ∈ desc(i)} γ_j X_j: one forward pass
/// (prefix sums over ancestors) and one backward pass (subtree sums).
template <typename Scalar, int N, typename Derived>
void muWeightedSum(const ModelTpl<Scalar, N>& model, DataTpl<Scalar, N>& data,
                   const Eigen::MatrixBase<Derived>& X) {
  const int n = model.nlinks();
  for (int i = 0; i < n; ++i) {
    const int p = model.parent(i);
    if (p == kBase)
      data.prefix.col(i).setZero();
    else
      data.prefix.col(i) = data.prefix.col(p) + X.col(p);
  }
  data.subtree.setZero();
  for (int i = n - 1; i >= 0; --i) {
    const int p = model.parent(i);
    if (p != kBase) data.subtree.col(p) += data.subtree.col(i) + model.gamma(i) * X.col(i);
  }
  for (int i = 0; i < n; ++i)
    data.mu_sum.col(i) =
        model.muDiag(i) * X.col(i) + model.gamma(i) * data.prefix.col(i) + data.subtree.col(i);
}

/// out_i = J_iᵀ F_i (rule J2) for the μ-weighted sums F in data.mu_sum, every link.
template <typename Scalar, int N, typename OutVector>
void projectMuSum(const ModelTpl<Scalar, N>& model, const DataTpl<Scalar, N>& data,
                  const Eigen::MatrixBase<OutVector>& out) {
  for (int i = 0; i < model.nlinks(); ++i) rodJacobianTransposeTimes(model, data, i, data.mu_sum.col(i), out);
}

}  // namespace detail
}  // namespace exodyn
