// exodyn — the velocity-product terms of h(q, q̇) (docs/model.md §4, rules C1–C3).
#pragma once

#include <Eigen/Core>

#include "exodyn/data.hpp"
#include "exodyn/detail/checks.hpp"
#include "exodyn/detail/mu_sum.hpp"
#include "exodyn/kinematics.hpp"
#include "exodyn/model.hpp"
#include "exodyn/rules/velocity.hpp"

namespace exodyn {

/// α_i (rule C1) of every link into data.alpha: the part of d²/dt² (l_i u_i) quadratic in
/// the rates. Needs the frames.
template <typename Scalar, int N, typename TangentVector>
void computeAlpha(const ModelTpl<Scalar, N>& model, DataTpl<Scalar, N>& data,
                  const Eigen::MatrixBase<TangentVector>& qd) {
  detail::checkVector(model, qd);
  for (int i = 0; i < model.nlinks(); ++i) {
    const rules::FrameComponents<Scalar> a =
        rules::alpha(data.length[i], data.cos_psi[i], data.sin_psi[i], Scalar(qd[model.idxPhi(i)]),
                     Scalar(qd[model.idxPsi(i)]), Scalar(qd[model.idxLength(i)]));
    data.alpha.col(i) = a.phi * data.e_phi.col(i) + a.psi * data.e_psi.col(i) + a.u * data.u.col(i);
  }
}

/// coriolis() at the frames already in data (phase two):
///   C3: coriolis_i = J_iᵀ Σ_j μ_ij α_j (C1, the sum by N1) + the rotary terms C2 of link i.
template <typename Scalar, int N, typename TangentVector>
const typename DataTpl<Scalar, N>::VectorQ& coriolisFromFrames(const ModelTpl<Scalar, N>& model,
                                                              DataTpl<Scalar, N>& data,
                                                              const Eigen::MatrixBase<TangentVector>& qd) {
  computeAlpha(model, data, qd);
  detail::muWeightedSum(model, data, data.alpha);
  detail::projectMuSum(model, data, data.coriolis);
  for (int i = 0; i < model.nlinks(); ++i) {
    const rules::AngleTerms<Scalar> c2 =
        rules::rotaryVelocityTerms(model.link(i).inertia, data.cos_psi[i], data.sin_psi[i],
                                   Scalar(qd[model.idxPhi(i)]), Scalar(qd[model.idxPsi(i)]));
    data.coriolis[model.idxPhi(i)] += c2.phi;
    data.coriolis[model.idxPsi(i)] += c2.psi;
  }
  return data.coriolis;
}

/// coriolis(q, q̇) into data.coriolis: every term of Lagrange's equations quadratic in q̇
/// (C3), in O(n).
template <typename Scalar, int N, typename ConfigVector, typename TangentVector>
const typename DataTpl<Scalar, N>::VectorQ& coriolis(const ModelTpl<Scalar, N>& model,
                                                    DataTpl<Scalar, N>& data,
                                                    const Eigen::MatrixBase<ConfigVector>& q,
                                                    const Eigen::MatrixBase<TangentVector>& qd) {
  computeFrames(model, data, q);
  return coriolisFromFrames(model, data, qd);
}

}  // namespace exodyn
