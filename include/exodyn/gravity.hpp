// exodyn — the gravity term ∂V_g/∂q (docs/model.md §6, rule G1).
#pragma once

#include <Eigen/Core>

#include "exodyn/data.hpp"
#include "exodyn/kinematics.hpp"
#include "exodyn/model.hpp"

namespace exodyn {

/// gravity(q) into data.gravity. With V_g = −Σ_k m_k g·c_k and γ_i = m_i n_i + Σ_{k∈desc(i)} m_k:
///   φ_i: −γ_i l_i cos ψ_i (g·e_phi_i),   ψ_i: −γ_i l_i (g·e_psi_i),   l_i: −γ_i (g·u_i).
/// For g = (0, 0, −g0): (0, γ_i g0 l_i cos ψ_i, γ_i g0 sin ψ_i), as in eqs. (9)–(10).
namespace detail {
/// gravity() at the frames already in data.
template <typename Scalar, int N>
void gravityFromFrames(const ModelTpl<Scalar, N>& model, DataTpl<Scalar, N>& data) {
  const auto& g = model.gravity();
  for (int i = 0; i < model.nlinks(); ++i) {
    const Scalar& gm = model.gamma(i);
    const Scalar& l = data.length[i];
    data.gravity[model.idxPhi(i)] = -gm * l * data.cos_psi[i] * g.dot(data.e_phi.col(i));
    data.gravity[model.idxPsi(i)] = -gm * l * g.dot(data.e_psi.col(i));
    data.gravity[model.idxLength(i)] = -gm * g.dot(data.u.col(i));
  }
}
}  // namespace detail

template <typename Scalar, int N, typename ConfigVector>
const typename DataTpl<Scalar, N>::VectorQ& gravity(const ModelTpl<Scalar, N>& model,
                                                   DataTpl<Scalar, N>& data,
                                                   const Eigen::MatrixBase<ConfigVector>& q) {
  computeFrames(model, data, q);
  detail::gravityFromFrames(model, data);
  return data.gravity;
}

}  // namespace exodyn
