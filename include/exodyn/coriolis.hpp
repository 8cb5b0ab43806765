// exodyn — the velocity-product terms of h(q, q̇) (docs/model.md §4, rules C1–C3).
#pragma once

#include <Eigen/Core>

#include "exodyn/data.hpp"
#include "exodyn/detail/mu_sum.hpp"
#include "exodyn/kinematics.hpp"
#include "exodyn/model.hpp"

namespace exodyn {

/// coriolis(q, q̇) into data.coriolis: every term of Lagrange's equations quadratic in q̇.
///   coriolis_i = J_iᵀ Σ_j μ_ij α_j  +  rotary terms of link i (C2):
///     φ_i: −2 I_i sin ψ_i cos ψ_i φ̇_i ψ̇_i,   ψ_i: I_i sin ψ_i cos ψ_i φ̇_i²,   l_i: 0,
/// with α_j of C1. The sum over j is evaluated in O(n) (docs/model.md §5).
namespace detail {
/// coriolis() at the frames already in data.
template <typename Scalar, int N, typename TangentVector>
void coriolisFromFrames(const ModelTpl<Scalar, N>& model, DataTpl<Scalar, N>& data,
                        const Eigen::MatrixBase<TangentVector>& qd) {
  detail::computeAlpha(model, data, qd);
  detail::muWeightedSum(model, data, data.alpha);
  detail::projectMuSum(model, data, data.coriolis);
  for (int i = 0; i < model.nlinks(); ++i) {
    const Scalar& I = model.link(i).inertia;
    const Scalar sc = data.sin_psi[i] * data.cos_psi[i];
    const Scalar &fd = qd[model.idxPhi(i)], &pd = qd[model.idxPsi(i)];
    data.coriolis[model.idxPhi(i)] -= Scalar(2) * I * sc * fd * pd;
    data.coriolis[model.idxPsi(i)] += I * sc * fd * fd;
  }
}
}  // namespace detail

template <typename Scalar, int N, typename ConfigVector, typename TangentVector>
const typename DataTpl<Scalar, N>::VectorQ& coriolis(const ModelTpl<Scalar, N>& model,
                                                    DataTpl<Scalar, N>& data,
                                                    const Eigen::MatrixBase<ConfigVector>& q,
                                                    const Eigen::MatrixBase<TangentVector>& qd) {
  computeFrames(model, data, q);
  detail::coriolisFromFrames(model, data, qd);
  return data.coriolis;
}

}  // namespace exodyn
