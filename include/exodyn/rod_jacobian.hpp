// exodyn — the rod Jacobian J_i and its transpose, inverse and inverse transpose
// (docs/model.md §3, rules J1–J4), in one place.
//
//   ṙ_i = d/dt (l_i u_i) = J_i (φ̇_i, ψ̇_i, l̇_i)ᵀ,   J_i = [l_i cos ψ_i e_φ,i,  l_i e_ψ,i,  u_i]
//
// J_i is the orthonormal frame (u, e_φ, e_ψ) times diag(l cos ψ, l, 1), so its inverse and
// inverse transpose are as cheap as J itself. All need the frames (computeFrames) in data.
#pragma once

#include <Eigen/Core>

#include "exodyn/data.hpp"
#include "exodyn/model.hpp"

namespace exodyn {

/// J1: the 3 × 3 Jacobian J_i of link i's rod vector (columns: φ_i, ψ_i, l_i).
template <typename Scalar, int N, typename Matrix3>
void rodJacobian(const DataTpl<Scalar, N>& data, int i, const Eigen::MatrixBase<Matrix3>& J_) {
  auto& J = const_cast<Eigen::MatrixBase<Matrix3>&>(J_).derived();
  const Scalar& l = data.length[i];
  J.col(0) = (l * data.cos_psi[i]) * data.e_phi.col(i);
  J.col(1) = l * data.e_psi.col(i);
  J.col(2) = data.u.col(i);
}

/// J1: J_i x for the components (x_φ, x_ψ, x_l) of link i (a rate or an acceleration).
template <typename Scalar, int N>
Eigen::Matrix<Scalar, 3, 1> rodJacobianTimes(const DataTpl<Scalar, N>& data, int i, const Scalar& x_phi,
                                             const Scalar& x_psi, const Scalar& x_l) {
  const Scalar& l = data.length[i];
  return (l * data.cos_psi[i] * x_phi) * data.e_phi.col(i) + (l * x_psi) * data.e_psi.col(i) +
         x_l * data.u.col(i);
}

/// J1 on link i's entries of a generalized vector x (3n).
template <typename Scalar, int N, typename Vector>
Eigen::Matrix<Scalar, 3, 1> rodJacobianTimes(const ModelTpl<Scalar, N>& model, const DataTpl<Scalar, N>& data,
                                             int i, const Eigen::MatrixBase<Vector>& x) {
  return rodJacobianTimes(data, i, Scalar(x[model.idxPhi(i)]), Scalar(x[model.idxPsi(i)]),
                          Scalar(x[model.idxLength(i)]));
}

/// J2: out_i = J_iᵀ F — a force F on link i's rod vector as generalized forces
/// (l cos ψ e_φ·F, l e_ψ·F, u·F), written into link i's entries of `out` (3n).
template <typename Scalar, int N, typename Vec3, typename OutVector>
void rodJacobianTransposeTimes(const ModelTpl<Scalar, N>& model, const DataTpl<Scalar, N>& data, int i,
                               const Eigen::MatrixBase<Vec3>& F, const Eigen::MatrixBase<OutVector>& out_) {
  auto& out = const_cast<Eigen::MatrixBase<OutVector>&>(out_).derived();
  const Scalar& l = data.length[i];
  out[model.idxPhi(i)] = l * data.cos_psi[i] * data.e_phi.col(i).dot(F);
  out[model.idxPsi(i)] = l * data.e_psi.col(i).dot(F);
  out[model.idxLength(i)] = data.u.col(i).dot(F);
}

/// J3: q̈_i = J_i⁻¹ w for a rod acceleration w, J_i⁻¹ = diag(1/(l cos ψ), 1/l, 1) [e_φ e_ψ u]ᵀ,
/// written into link i's entries of `out` (3n).
template <typename Scalar, int N, typename Vec3, typename OutVector>
void rodJacobianInverseTimes(const ModelTpl<Scalar, N>& model, const DataTpl<Scalar, N>& data, int i,
                             const Eigen::MatrixBase<Vec3>& w, const Eigen::MatrixBase<OutVector>& out_) {
  auto& out = const_cast<Eigen::MatrixBase<OutVector>&>(out_).derived();
  const Scalar& l = data.length[i];
  out[model.idxPhi(i)] = data.e_phi.col(i).dot(w) / (l * data.cos_psi[i]);
  out[model.idxPsi(i)] = data.e_psi.col(i).dot(w) / l;
  out[model.idxLength(i)] = data.u.col(i).dot(w);
}

/// J4: z_i = J_i⁻ᵀ (b_φ, b_ψ, b_l): generalized forces of link i as a force on its rod vector.
template <typename Scalar, int N>
Eigen::Matrix<Scalar, 3, 1> rodJacobianInverseTransposeTimes(const DataTpl<Scalar, N>& data, int i,
                                                             const Scalar& b_phi, const Scalar& b_psi,
                                                             const Scalar& b_l) {
  const Scalar& l = data.length[i];
  return (b_phi / (l * data.cos_psi[i])) * data.e_phi.col(i) + (b_psi / l) * data.e_psi.col(i) +
         b_l * data.u.col(i);
}

/// J4 on link i's entries of a generalized vector b (3n).
template <typename Scalar, int N, typename Vector>
Eigen::Matrix<Scalar, 3, 1> rodJacobianInverseTransposeTimes(const ModelTpl<Scalar, N>& model,
                                                             const DataTpl<Scalar, N>& data, int i,
                                                             const Eigen::MatrixBase<Vector>& b) {
  return rodJacobianInverseTransposeTimes(data, i, Scalar(b[model.idxPhi(i)]), Scalar(b[model.idxPsi(i)]),
                                          Scalar(b[model.idxLength(i)]));
}

}  // namespace exodyn
