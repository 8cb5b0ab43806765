// exodyn — inverse and forward dynamics of M(q) q̈ + h(q, q̇) = Q (docs/model.md §5, §8).
#pragma once

#include <Eigen/Core>

#include "exodyn/axial.hpp"
#include "exodyn/coriolis.hpp"
#include "exodyn/data.hpp"
#include "exodyn/detail/mu_sum.hpp"
#include "exodyn/gravity.hpp"
#include "exodyn/kinematics.hpp"
#include "exodyn/mass_matrix.hpp"
#include "exodyn/model.hpp"

namespace exodyn {

/// h(q, q̇) = coriolis + gravity + elastic + damping into data.h (each term also left in
/// its own member of data).
template <typename Scalar, int N, typename ConfigVector, typename TangentVector>
const typename DataTpl<Scalar, N>::VectorQ& bias(const ModelTpl<Scalar, N>& model,
                                                DataTpl<Scalar, N>& data,
                                                const Eigen::MatrixBase<ConfigVector>& q,
                                                const Eigen::MatrixBase<TangentVector>& qd) {
  computeFrames(model, data, q);
  detail::coriolisFromFrames(model, data, qd);
  detail::gravityFromFrames(model, data);
  elastic(model, data, q);
  damping(model, data, qd);
  data.h = data.coriolis + data.gravity + data.elastic + data.damping;
  return data.h;
}

/// Q = M(q) q̈ + h(q, q̇) into data.tau, in O(n) without forming M (docs/model.md §5):
///   Q_i = J_iᵀ Σ_j μ_ij a_j + rotary terms + gravity + elastic + damping,
/// with a_j = J_j q̈_j + α_j the acceleration d²/dt² (l_j u_j). Allocation-free.
template <typename Scalar, int N, typename ConfigVector, typename TangentVector,
          typename AccelerationVector>
const typename DataTpl<Scalar, N>::VectorQ& inverseDynamics(
    const ModelTpl<Scalar, N>& model, DataTpl<Scalar, N>& data,
    const Eigen::MatrixBase<ConfigVector>& q, const Eigen::MatrixBase<TangentVector>& qd,
    const Eigen::MatrixBase<AccelerationVector>& qdd) {
  computeFrames(model, data, q);
  detail::computeAlpha(model, data, qd);
  computeRodVelocities(model, data, qdd);  // J_j q̈_j, into rod_velocity as scratch
  data.rod_acceleration = data.rod_velocity + data.alpha;
  detail::muWeightedSum(model, data, data.rod_acceleration);
  detail::projectMuSum(model, data, data.tau);
  detail::gravityFromFrames(model, data);
  elastic(model, data, q);
  damping(model, data, qd);
  for (int i = 0; i < model.nlinks(); ++i) {
    // Rotary part of T: ½ I (ψ̇² + cos²ψ φ̇²) (docs/model.md §4, C2).
    const Scalar& I = model.link(i).inertia;
    const Scalar &c = data.cos_psi[i], &s = data.sin_psi[i];
    const int f = model.idxPhi(i), p = model.idxPsi(i);
    data.tau[f] += I * (c * c * qdd[f] - Scalar(2) * s * c * qd[f] * qd[p]);
    data.tau[p] += I * (qdd[p] + s * c * qd[f] * qd[f]);
  }
  data.tau += data.gravity + data.elastic + data.damping;
  return data.tau;
}

/// q̈ = M(q)⁻¹ (Q − h(q, q̇)) into data.qdd by dense Cholesky of M. Allocation-free
/// once data is set up. M must be positive definite: cos ψ_i ≠ 0, l_i > 0 and a
/// regular model (validate()). data.llt.info() reports a failed factorization.
template <typename Scalar, int N, typename ConfigVector, typename TangentVector,
          typename ForceVector>
const typename DataTpl<Scalar, N>::VectorQ& forwardDynamics(
    const ModelTpl<Scalar, N>& model, DataTpl<Scalar, N>& data,
    const Eigen::MatrixBase<ConfigVector>& q, const Eigen::MatrixBase<TangentVector>& qd,
    const Eigen::MatrixBase<ForceVector>& Q) {
  bias(model, data, q, qd);  // computes the frames
  detail::massMatrixFromFrames(model, data);
  data.llt.compute(data.M);
  data.qdd = Q - data.h;
  data.llt.solveInPlace(data.qdd);
  return data.qdd;
}

/// q̈ = M(q)⁻¹ (Q − h(q, q̇)) into data.qdd in O(n), exact, without forming M
/// (docs/model.md §8.2). With r_i = l_i u_i and the distal points d_i, M = Bᵀ K B with
/// B = blockdiag(J_i), and in distal-point velocities (ṙ_i = ḋ_i − ḋ_parent) the kinetic
/// energy couples only a link and its parent:
///   T_i = ½ m_i |(1 − n_i) ḋ_p + n_i ḋ_i|² + ½ (ḋ_i − ḋ_p)ᵀ P_i (ḋ_i − ḋ_p),
///   P_i = (I_i / l_i²)(I₃ − u_i u_iᵀ),
/// so its matrix K' is tree-structured (block tridiagonal for a chain) and is factored
/// leaves-to-root with 3×3 blocks, without fill-in. Allocation-free. Requires cos ψ_i ≠ 0,
/// l_i > 0 and a regular model; returns false if a 3×3 pivot block is not positive definite.
template <typename Scalar, int N, typename ConfigVector, typename TangentVector,
          typename ForceVector>
bool forwardDynamicsRecursive(const ModelTpl<Scalar, N>& model, DataTpl<Scalar, N>& data,
                              const Eigen::MatrixBase<ConfigVector>& q,
                              const Eigen::MatrixBase<TangentVector>& qd,
                              const Eigen::MatrixBase<ForceVector>& Q) {
  using Matrix3 = Eigen::Matrix<Scalar, 3, 3>;
  bias(model, data, q, qd);  // also computes the frames
  const int n = model.nlinks();
  // z_i = J_i⁻ᵀ (Q − h)_i: the generalized force as a force on the rod vector r_i.
  for (int i = 0; i < n; ++i) {
    const int f = model.idxPhi(i), p = model.idxPsi(i), r = model.idxLength(i);
    const Scalar& l = data.length[i];
    data.fd_rhs.col(i) = ((Q[f] - data.h[f]) / (l * data.cos_psi[i])) * data.e_phi.col(i) +
                         ((Q[p] - data.h[p]) / l) * data.e_psi.col(i) + (Q[r] - data.h[r]) * data.u.col(i);
  }
  // Distal-point form: rhs'_i = z_i − Σ_{children c} z_c (Aᵀ z; parents first, so each z_c
  // is subtracted before it is changed itself), and the blocks of K'.
  for (int i = 0; i < n; ++i) {
    const int p = model.parent(i);
    if (p != kBase) data.fd_rhs.col(p) -= data.fd_rhs.col(i);
  }
  for (int i = 0; i < n; ++i) data.fd_diag.template block<3, 3>(0, 3 * i).setZero();
  for (int i = 0; i < n; ++i) {
    const auto& L = model.link(i);
    const Scalar& l = data.length[i];
    const Matrix3 P = (L.inertia / (l * l)) *
                      (Matrix3::Identity() - data.u.col(i) * data.u.col(i).transpose());
    const Scalar nn = L.com_ratio, mm = L.mass;
    data.fd_diag.template block<3, 3>(0, 3 * i) += P + Matrix3::Identity() * (mm * nn * nn);
    const int p = model.parent(i);
    if (p != kBase) {
      data.fd_diag.template block<3, 3>(0, 3 * p) +=
          P + Matrix3::Identity() * (mm * (Scalar(1) - nn) * (Scalar(1) - nn));
      data.fd_coupling.template block<3, 3>(0, 3 * i) = Matrix3::Identity() * (mm * nn * (Scalar(1) - nn)) - P;
    }
  }
  // Leaves to root: eliminate link i into its parent. D_i ← D_i⁻¹ is kept for the way back.
  for (int i = n - 1; i >= 0; --i) {
    Eigen::LLT<Matrix3> llt(data.fd_diag.template block<3, 3>(0, 3 * i));
    if (llt.info() != Eigen::Success) return false;
    const int p = model.parent(i);
    if (p != kBase) {
      const auto C = data.fd_coupling.template block<3, 3>(0, 3 * i);  // K'(i, p) = K'(p, i)
      const Matrix3 DinvC = llt.solve(C);
      data.fd_diag.template block<3, 3>(0, 3 * p) -= C.transpose() * DinvC;
      data.fd_rhs.col(p) -= DinvC.transpose() * data.fd_rhs.col(i);
    }
    data.fd_diag.template block<3, 3>(0, 3 * i) = llt.solve(Matrix3::Identity());
  }
  // Root to leaves: v_i = D_i⁻¹ (rhs_i − C_i v_p) (distal-point accelerations); then the rod
  // accelerations w_i = v_i − v_p and q̈_i = J_i⁻¹ w_i.
  for (int i = 0; i < n; ++i) {
    const int p = model.parent(i);
    if (p != kBase)
      data.fd_sol.col(i) = data.fd_diag.template block<3, 3>(0, 3 * i) *
                           (data.fd_rhs.col(i) - data.fd_coupling.template block<3, 3>(0, 3 * i) * data.fd_sol.col(p));
    else
      data.fd_sol.col(i) = data.fd_diag.template block<3, 3>(0, 3 * i) * data.fd_rhs.col(i);
  }
  for (int i = 0; i < n; ++i) {
    const int p = model.parent(i);
    const Eigen::Matrix<Scalar, 3, 1> w =
        p != kBase ? Eigen::Matrix<Scalar, 3, 1>(data.fd_sol.col(i) - data.fd_sol.col(p))
                   : Eigen::Matrix<Scalar, 3, 1>(data.fd_sol.col(i));
    const Scalar& l = data.length[i];
    data.qdd[model.idxPhi(i)] = data.e_phi.col(i).dot(w) / (l * data.cos_psi[i]);
    data.qdd[model.idxPsi(i)] = data.e_psi.col(i).dot(w) / l;
    data.qdd[model.idxLength(i)] = data.u.col(i).dot(w);
  }
  return true;
}

}  // namespace exodyn
