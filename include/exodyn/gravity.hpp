// exodyn — the gravity term ∂V_g/∂q (docs/model.md §6, rule G1).
#pragma once

#include <Eigen/Core>

#include "exodyn/data.hpp"
#include "exodyn/kinematics.hpp"
#include "exodyn/model.hpp"
#include "exodyn/rules/gravity.hpp"

namespace exodyn {

namespace detail {
/// G1 for link i at the frames in data.
template <typename Scalar, int N>
rules::LinkTerms<Scalar> gravityOfLink(const ModelTpl<Scalar, N>& model, const DataTpl<Scalar, N>& data, int i) {
  const auto& g = model.gravity();
  return rules::gravityTerms(model.gamma(i), data.length[i], data.cos_psi[i], Scalar(g.dot(data.e_phi.col(i))),
                             Scalar(g.dot(data.e_psi.col(i))), Scalar(g.dot(data.u.col(i))));
}
}  // namespace detail

/// gravity() at the frames already in data (phase two), by G1.
template <typename Scalar, int N>
const typename DataTpl<Scalar, N>::VectorQ& gravityFromFrames(const ModelTpl<Scalar, N>& model,
                                                             DataTpl<Scalar, N>& data) {
  for (int i = 0; i < model.nlinks(); ++i) {
    const rules::LinkTerms<Scalar> t = detail::gravityOfLink(model, data, i);
    data.gravity[model.idxPhi(i)] = t.phi;
    data.gravity[model.idxPsi(i)] = t.psi;
    data.gravity[model.idxLength(i)] = t.length;
  }
  return data.gravity;
}

/// gravity(q) into data.gravity (G1): for g = (0, 0, −g0), (0, γ_i g0 l_i cos ψ_i, γ_i g0 sin ψ_i).
template <typename Scalar, int N, typename ConfigVector>
const typename DataTpl<Scalar, N>::VectorQ& gravity(const ModelTpl<Scalar, N>& model,
                                                   DataTpl<Scalar, N>& data,
                                                   const Eigen::MatrixBase<ConfigVector>& q) {
  computeFrames(model, data, q);
  return gravityFromFrames(model, data);
}

}  // namespace exodyn
