// exodyn — inverse and forward dynamics of M(q) q̈ + h(q, q̇) = Q (docs/model.md §5, §8).
//
// Two phases, as in Pinocchio: computeFrames(model, data, q) once, then any of the
// `…FromFrames` terms (massMatrixFromFrames, coriolisFromFrames, gravityFromFrames,
// elasticFromFrames, biasFromFrames); computeAllTerms does both phases for every term.
#pragma once

#include <Eigen/Core>

#include "exodyn/axial.hpp"
#include "exodyn/coriolis.hpp"
#include "exodyn/data.hpp"
#include "exodyn/detail/checks.hpp"
#include "exodyn/detail/mu_sum.hpp"
#include "exodyn/gravity.hpp"
#include "exodyn/kinematics.hpp"
#include "exodyn/mass_matrix.hpp"
#include "exodyn/mass_solve.hpp"
#include "exodyn/model.hpp"
#include "exodyn/rod_jacobian.hpp"
#include "exodyn/rules/axial.hpp"
#include "exodyn/rules/mass.hpp"
#include "exodyn/rules/velocity.hpp"

namespace exodyn {

/// bias() at the frames already in data (phase two): h = coriolis + gravity + elastic +
/// damping into data.h, each term also left in its own member.
template <typename Scalar, int N, typename TangentVector>
const typename DataTpl<Scalar, N>::VectorQ& biasFromFrames(const ModelTpl<Scalar, N>& model,
                                                          DataTpl<Scalar, N>& data,
                                                          const Eigen::MatrixBase<TangentVector>& qd) {
  coriolisFromFrames(model, data, qd);
  gravityFromFrames(model, data);
  elasticFromFrames(model, data);
  damping(model, data, qd);
  data.h = data.coriolis + data.gravity + data.elastic + data.damping;
  return data.h;
}

/// h(q, q̇) = coriolis + gravity + elastic + damping into data.h (each term also left in
/// its own member of data).
template <typename Scalar, int N, typename ConfigVector, typename TangentVector>
const typename DataTpl<Scalar, N>::VectorQ& bias(const ModelTpl<Scalar, N>& model,
                                                DataTpl<Scalar, N>& data,
                                                const Eigen::MatrixBase<ConfigVector>& q,
                                                const Eigen::MatrixBase<TangentVector>& qd) {
  computeFrames(model, data, q);
  return biasFromFrames(model, data, qd);
}

/// Every term at (q, q̇) with the frames computed once: data.M, data.coriolis, data.gravity,
/// data.elastic, data.damping and data.h (what `exosim eval` prints).
template <typename Scalar, int N, typename ConfigVector, typename TangentVector>
void computeAllTerms(const ModelTpl<Scalar, N>& model, DataTpl<Scalar, N>& data,
                     const Eigen::MatrixBase<ConfigVector>& q, const Eigen::MatrixBase<TangentVector>& qd) {
  computeFrames(model, data, q);
  massMatrixFromFrames(model, data);
  biasFromFrames(model, data, qd);
}

/// Q = M(q) q̈ + h(q, q̇) into data.tau, in O(n) without forming M (rule N2, docs/model.md §5):
///   Q_i = J_iᵀ Σ_j μ_ij r̈_j + rotary terms (M3's rotary part, C2) + gravity + elastic + damping,
/// with r̈_j = J_j q̈_j + α_j the acceleration d²/dt² (l_j u_j). Allocation-free.
template <typename Scalar, int N, typename ConfigVector, typename TangentVector,
          typename AccelerationVector>
const typename DataTpl<Scalar, N>::VectorQ& inverseDynamics(
    const ModelTpl<Scalar, N>& model, DataTpl<Scalar, N>& data,
    const Eigen::MatrixBase<ConfigVector>& q, const Eigen::MatrixBase<TangentVector>& qd,
    const Eigen::MatrixBase<AccelerationVector>& qdd) {
  detail::checkVector(model, qdd);
  computeFrames(model, data, q);
  computeAlpha(model, data, qd);
  for (int i = 0; i < model.nlinks(); ++i)
    data.rod_acceleration.col(i) = rodJacobianTimes(model, data, i, qdd) + data.alpha.col(i);  // J1, C1
  detail::muWeightedSum(model, data, data.rod_acceleration);  // N1
  detail::projectMuSum(model, data, data.tau);                 // J2
  gravityFromFrames(model, data);
  elasticFromFrames(model, data);
  damping(model, data, qd);
  for (int i = 0; i < model.nlinks(); ++i) {
    const Scalar& I = model.link(i).inertia;
    const Scalar &c = data.cos_psi[i], &s = data.sin_psi[i];
    const int f = model.idxPhi(i), p = model.idxPsi(i);
    const rules::MassDiagonal<Scalar> rot = rules::rotaryInertia(I, c);                     // M3
    const rules::AngleTerms<Scalar> c2 = rules::rotaryVelocityTerms(I, c, s, Scalar(qd[f]), Scalar(qd[p]));  // C2
    data.tau[f] += rot.phi * qdd[f] + c2.phi;
    data.tau[p] += rot.psi * qdd[p] + c2.psi;
  }
  data.tau += data.gravity + data.elastic + data.damping;
  return data.tau;
}

/// q̈ = M(q)⁻¹ (Q − h(q, q̇)) into data.qdd by dense Cholesky of M (docs/model.md §8.1).
/// Allocation-free once data is set up (up to about 130 links). M must be positive definite:
/// cos ψ_i ≠ 0, l_i > 0 and a regular model (validate()). On a failed factorization
/// data.mass_factor_info is NumericalIssue and data.qdd is NaN, as for
/// forwardDynamicsRecursive.
template <typename Scalar, int N, typename ConfigVector, typename TangentVector,
          typename ForceVector>
const typename DataTpl<Scalar, N>::VectorQ& forwardDynamics(
    const ModelTpl<Scalar, N>& model, DataTpl<Scalar, N>& data,
    const Eigen::MatrixBase<ConfigVector>& q, const Eigen::MatrixBase<TangentVector>& qd,
    const Eigen::MatrixBase<ForceVector>& Q) {
  detail::checkVector(model, Q);
  computeAllTerms(model, data, q, qd);
  data.llt.compute(data.M);
  data.mass_factor_info = data.llt.info();
  if (data.mass_factor_info != Eigen::Success) {
    data.qdd.setConstant(Eigen::NumTraits<Scalar>::quiet_NaN());
    return data.qdd;
  }
  data.qdd = Q - data.h;
  data.llt.solveInPlace(data.qdd);
  return data.qdd;
}

namespace detail {
/// O4: the right-hand side of K a = J⁻ᵀ (Q − C2 − G1 − S1 − S2) + P α into data.fd_rhs, at
/// the frames and α in data (computeFrames, computeAlpha).
template <typename Scalar, int N, typename TangentVector, typename ForceVector>
void rodForces(const ModelTpl<Scalar, N>& model, DataTpl<Scalar, N>& data,
               const Eigen::MatrixBase<TangentVector>& qd, const Eigen::MatrixBase<ForceVector>& Q) {
  for (int i = 0; i < model.nlinks(); ++i) {
    const auto& L = model.link(i);
    const Scalar &c = data.cos_psi[i], &s = data.sin_psi[i], &l = data.length[i];
    const int f = model.idxPhi(i), p = model.idxPsi(i), r = model.idxLength(i);
    // O4: the generalized forces less the terms that are not in K a: the rotary velocity
    // terms (C2), gravity (G1), spring and damper (S1, S2).
    const rules::AngleTerms<Scalar> c2 = rules::rotaryVelocityTerms(L.inertia, c, s, Scalar(qd[f]), Scalar(qd[p]));
    const rules::LinkTerms<Scalar> g1 = detail::gravityOfLink(model, data, i);
    const Scalar bf = Q[f] - c2.phi - g1.phi;
    const Scalar bp = Q[p] - c2.psi - g1.psi;
    const Scalar br = Q[r] - g1.length - rules::springForce(L.stiffness, l, L.rest_length) -
                      rules::damperForce(L.damping, Scalar(qd[r]));
    const auto& a = data.alpha.col(i);
    const auto& u = data.u.col(i);
    data.fd_rhs.col(i) = rodJacobianInverseTransposeTimes(data, i, bf, bp, br) +       // J4
                         detail::rotaryRodCoefficient(model, data, i) * (a - u * u.dot(a));  // + P_i α_i (O1)
  }
}
}  // namespace detail

/// q̈ = M(q)⁻¹ (Q − h(q, q̇)) into data.qdd in O(n), exact, without forming M — the fast path
/// (docs/model.md §8.2). With the rod accelerations a_i = J_i q̈_i + α_i, Lagrange's equations
/// read (rule O4) K a = J⁻ᵀ (Q − C2 − G1 − S1 − S2) + P α, solved with the O(n) factor of
/// factorMass (O1–O3); then q̈_i = J_i⁻¹ (a_i − α_i) (rule O5). Allocation-free.
/// On a failed factorization (cos ψ_i = 0, l_i = 0, singular model) data.mass_factor_info is
/// NumericalIssue and data.qdd is NaN.
template <typename Scalar, int N, typename ConfigVector, typename TangentVector,
          typename ForceVector>
const typename DataTpl<Scalar, N>::VectorQ& forwardDynamicsRecursive(
    const ModelTpl<Scalar, N>& model, DataTpl<Scalar, N>& data,
    const Eigen::MatrixBase<ConfigVector>& q, const Eigen::MatrixBase<TangentVector>& qd,
    const Eigen::MatrixBase<ForceVector>& Q) {
  detail::checkVector(model, qd);
  detail::checkVector(model, Q);
  computeFrames(model, data, q);
  if (factorMass(model, data) != Eigen::Success) {
    data.qdd.setConstant(Eigen::NumTraits<Scalar>::quiet_NaN());
    return data.qdd;
  }
  computeAlpha(model, data, qd);
  detail::rodForces(model, data, qd, Q);  // O4
  detail::solveRodSystem(model, data);  // O3
  for (int i = 0; i < model.nlinks(); ++i)
    rodJacobianInverseTimes(model, data, i, data.fd_sol.col(i) - data.alpha.col(i), data.qdd);  // O5, J3
  return data.qdd;
}


}  // namespace exodyn
