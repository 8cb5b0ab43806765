// exodyn — inverse and forward dynamics of M(q) q̈ + h(q, q̇) = Q (docs/model.md §5, §8).
#pragma once

#include <Eigen/Core>

#include <limits>

#include "exodyn/axial.hpp"
#include "exodyn/coriolis.hpp"
#include "exodyn/data.hpp"
#include "exodyn/detail/mu_sum.hpp"
#include "exodyn/gravity.hpp"
#include "exodyn/kinematics.hpp"
#include "exodyn/mass_matrix.hpp"
#include "exodyn/mass_solve.hpp"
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

/// q̈ = M(q)⁻¹ (Q − h(q, q̇)) into data.qdd in O(n), exact, without forming M — the fast path
/// (docs/model.md §8.2). With the rod accelerations a_i = J_i q̈_i + α_i, Lagrange's equations
/// read K a = J⁻ᵀ (Q − rotary velocity terms − gravity − elastic − damping) + P α, solved with
/// the O(n) factor of factorMass; then q̈_i = J_i⁻¹ (a_i − α_i). Allocation-free.
/// data.mass_factor_info reports a failed factorization (cos ψ_i = 0, l_i = 0, singular model).
template <typename Scalar, int N, typename ConfigVector, typename TangentVector,
          typename ForceVector>
const typename DataTpl<Scalar, N>::VectorQ& forwardDynamicsRecursive(
    const ModelTpl<Scalar, N>& model, DataTpl<Scalar, N>& data,
    const Eigen::MatrixBase<ConfigVector>& q, const Eigen::MatrixBase<TangentVector>& qd,
    const Eigen::MatrixBase<ForceVector>& Q) {
  computeFrames(model, data, q);
  if (factorMass(model, data) != Eigen::Success) {
    data.qdd.setConstant(std::numeric_limits<Scalar>::quiet_NaN());
    return data.qdd;
  }
  detail::computeAlpha(model, data, qd);
  const auto& g = model.gravity();
  for (int i = 0; i < model.nlinks(); ++i) {
    const auto& L = model.link(i);
    const Scalar &c = data.cos_psi[i], &s = data.sin_psi[i], &l = data.length[i];
    const int f = model.idxPhi(i), p = model.idxPsi(i), r = model.idxLength(i);
    // Generalized forces less the terms that are not in K a: rotary velocity terms (C2),
    // gravity (G1), spring and damper (S1, S2).
    const Scalar gm = model.gamma(i);
    const Scalar bf = Q[f] + Scalar(2) * L.inertia * s * c * qd[f] * qd[p] +
                      gm * l * c * g.dot(data.e_phi.col(i));
    const Scalar bp = Q[p] - L.inertia * s * c * qd[f] * qd[f] + gm * l * g.dot(data.e_psi.col(i));
    const Scalar br = Q[r] + gm * g.dot(data.u.col(i)) - L.stiffness * (l - L.rest_length) -
                      L.damping * qd[r];
    const auto& a = data.alpha.col(i);
    const auto& u = data.u.col(i);
    data.fd_rhs.col(i) = (bf / (l * c)) * data.e_phi.col(i) + (bp / l) * data.e_psi.col(i) + br * u +
                         (L.inertia / (l * l)) * (a - u * u.dot(a));  // + P_i α_i
  }
  detail::solveRodSystem(model, data);
  for (int i = 0; i < model.nlinks(); ++i)
    detail::toGeneralized(model, data, i, data.fd_sol.col(i) - data.alpha.col(i), data.qdd);
  return data.qdd;
}

}  // namespace exodyn
