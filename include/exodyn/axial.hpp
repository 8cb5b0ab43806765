// exodyn — the axial spring and damper of each link (docs/model.md §7, rules S1–S2).
#pragma once

#include <Eigen/Core>

#include "exodyn/data.hpp"
#include "exodyn/model.hpp"

namespace exodyn {

/// elastic(q) into data.elastic: ∂/∂q Σ ½ k_i Δl_i², nonzero only in the l rows:
/// k_i (l_i − l0_i), with Δl = l − l0 (extension positive; the seed's eq. (1) has the opposite sign).
template <typename Scalar, int N, typename ConfigVector>
const typename DataTpl<Scalar, N>::VectorQ& elastic(const ModelTpl<Scalar, N>& model,
                                                   DataTpl<Scalar, N>& data,
                                                   const Eigen::MatrixBase<ConfigVector>& q) {
  data.elastic.setZero();
  for (int i = 0; i < model.nlinks(); ++i) {
    const auto& L = model.link(i);
    data.elastic[model.idxLength(i)] = L.stiffness * (q[model.idxLength(i)] - L.rest_length);
  }
  return data.elastic;
}

/// damping(q̇) into data.damping: ∂R/∂q̇ of R = Σ ½ c_i l̇_i², i.e. c_i l̇_i in the l rows.
template <typename Scalar, int N, typename TangentVector>
const typename DataTpl<Scalar, N>::VectorQ& damping(const ModelTpl<Scalar, N>& model,
                                                   DataTpl<Scalar, N>& data,
                                                   const Eigen::MatrixBase<TangentVector>& qd) {
  data.damping.setZero();
  for (int i = 0; i < model.nlinks(); ++i)
    data.damping[model.idxLength(i)] = model.link(i).damping * qd[model.idxLength(i)];
  return data.damping;
}

}  // namespace exodyn
