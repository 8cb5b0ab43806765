// exodyn — the μ-weighted sums F_i = Σ_j μ_ij X_j in O(n) (docs/model.md §5).
#pragma once

#include <Eigen/Core>

#include "exodyn/data.hpp"
#include "exodyn/model.hpp"

namespace exodyn {
namespace detail {

/// data.mu_sum.col(i) = Σ_j μ_ij X.col(j) for a 3 × n matrix X, using the structure of μ
/// (docs/model.md §2): μ_ii on the diagonal, γ_j for every ancestor pair (a, j), 0 across
/// branches. So F_i = μ_ii X_i + γ_i Σ_{a ∈ anc(i)} X_a + Σ_{j ∈ desc(i)} γ_j X_j: one
/// forward pass (prefix sums over ancestors) and one backward pass (subtree sums).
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

/// α_i: the part of d²/dt² (l_i u_i) that is quadratic in the rates (docs/model.md §4, C1):
///   α = (2 cos ψ l̇ φ̇ − 2 l sin ψ φ̇ ψ̇) e_phi + (2 l̇ ψ̇ + l sin ψ cos ψ φ̇²) e_psi
///       − l (cos²ψ φ̇² + ψ̇²) u.
/// Needs the frames of q.
template <typename Scalar, int N, typename TangentVector>
void computeAlpha(const ModelTpl<Scalar, N>& model, DataTpl<Scalar, N>& data,
                  const Eigen::MatrixBase<TangentVector>& qd) {
  for (int i = 0; i < model.nlinks(); ++i) {
    const Scalar &c = data.cos_psi[i], &s = data.sin_psi[i], &l = data.length[i];
    const Scalar &fd = qd[model.idxPhi(i)], &pd = qd[model.idxPsi(i)], &ld = qd[model.idxLength(i)];
    data.alpha.col(i) = (Scalar(2) * c * ld * fd - Scalar(2) * l * s * fd * pd) * data.e_phi.col(i) +
                        (Scalar(2) * ld * pd + l * s * c * fd * fd) * data.e_psi.col(i) -
                        (l * (c * c * fd * fd + pd * pd)) * data.u.col(i);
  }
}

/// Projects the μ-weighted sum onto the generalized coordinates: out_{φ_i} = l cos ψ e_phi·F_i,
/// out_{ψ_i} = l e_psi·F_i, out_{l_i} = u·F_i, i.e. out_i = J_iᵀ F_i (docs/model.md §3).
template <typename Scalar, int N, typename OutVector>
void projectMuSum(const ModelTpl<Scalar, N>& model, const DataTpl<Scalar, N>& data,
                  const Eigen::MatrixBase<OutVector>& out_) {
  auto& out = const_cast<Eigen::MatrixBase<OutVector>&>(out_).derived();
  for (int i = 0; i < model.nlinks(); ++i) {
    const Scalar& l = data.length[i];
    out[model.idxPhi(i)] = l * data.cos_psi[i] * data.e_phi.col(i).dot(data.mu_sum.col(i));
    out[model.idxPsi(i)] = l * data.e_psi.col(i).dot(data.mu_sum.col(i));
    out[model.idxLength(i)] = data.u.col(i).dot(data.mu_sum.col(i));
  }
}

}  // namespace detail
}  // namespace exodyn
