// exodyn — the axial spring and damper of each link (docs/model.md §7, rules S1–S2).
#pragma once

#include <Eigen/Core>

#include "exodyn/data.hpp"
#include "exodyn/detail/checks.hpp"
#include "exodyn/model.hpp"
#include "exodyn/rules/axial.hpp"

namespace exodyn {

namespace detail {
/// S1 for every link, with l_i = length(i).
template <typename Scalar, int N, typename LengthOf>
const typename DataTpl<Scalar, N>::VectorQ& springForces(const ModelTpl<Scalar, N>& model,
                                                        DataTpl<Scalar, N>& data, const LengthOf& length) {
  data.elastic.setZero();
  for (int i = 0; i < model.nlinks(); ++i) {
    const auto& L = model.link(i);
    data.elastic[model.idxLength(i)] = rules::springForce(L.stiffness, Scalar(length(i)), L.rest_length);
  }
  return data.elastic;
}
}  // namespace detail

/// elastic(q) into data.elastic: ∂/∂q Σ ½ k_i Δl_i², nonzero only in the l rows (S1).
template <typename Scalar, int N, typename ConfigVector>
const typename DataTpl<Scalar, N>::VectorQ& elastic(const ModelTpl<Scalar, N>& model,
                                                   DataTpl<Scalar, N>& data,
                                                   const Eigen::MatrixBase<ConfigVector>& q) {
  detail::checkVector(model, q);
  return detail::springForces(model, data, [&](int i) { return q[model.idxLength(i)]; });
}

/// elastic() at the frames already in data (phase two: the lengths l_i are in data).
template <typename Scalar, int N>
const typename DataTpl<Scalar, N>::VectorQ& elasticFromFrames(const ModelTpl<Scalar, N>& model,
                                                             DataTpl<Scalar, N>& data) {
  return detail::springForces(model, data, [&](int i) { return data.length[i]; });
}

/// damping(q̇) into data.damping: ∂R/∂q̇ of R = Σ ½ c_i l̇_i², i.e. c_i l̇_i in the l rows (S2).
template <typename Scalar, int N, typename TangentVector>
const typename DataTpl<Scalar, N>::VectorQ& damping(const ModelTpl<Scalar, N>& model,
                                                   DataTpl<Scalar, N>& data,
                                                   const Eigen::MatrixBase<TangentVector>& qd) {
  detail::checkVector(model, qd);
  data.damping.setZero();
  for (int i = 0; i < model.nlinks(); ++i)
    data.damping[model.idxLength(i)] = rules::damperForce(model.link(i).damping, Scalar(qd[model.idxLength(i)]));
  return data.damping;
}

}  // namespace exodyn
