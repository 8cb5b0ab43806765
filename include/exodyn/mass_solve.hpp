// exodyn — O(n) factorization of the mass matrix and solves with it, without forming M
// (docs/model.md §8.2, rules O1–O3).
#pragma once

#include <Eigen/Core>

#include "exodyn/data.hpp"
#include "exodyn/detail/checks.hpp"
#include "exodyn/kinematics.hpp"
#include "exodyn/model.hpp"
#include "exodyn/rod_jacobian.hpp"

namespace exodyn {
namespace detail {

/// Inverse of a symmetric 3×3 matrix by cofactors; false unless A is positive definite
/// (Sylvester: the leading minors are positive) and not numerically singular: each minor
/// must exceed `tiny` (≈ 450 ε: 1e-13 for double) of the product of its diagonal entries
/// (its Hadamard bound).
template <typename Scalar>
bool invertSpd3(const Eigen::Matrix<Scalar, 3, 3>& A, Eigen::Matrix<Scalar, 3, 3>& inv) {
  const Scalar c00 = A(1, 1) * A(2, 2) - A(1, 2) * A(1, 2);
  const Scalar c01 = A(0, 2) * A(1, 2) - A(0, 1) * A(2, 2);
  const Scalar c02 = A(0, 1) * A(1, 2) - A(0, 2) * A(1, 1);
  const Scalar det = A(0, 0) * c00 + A(0, 1) * c01 + A(0, 2) * c02;
  const Scalar minor2 = A(0, 0) * A(1, 1) - A(0, 1) * A(0, 1);
  const Scalar tiny = Scalar(450) * Scalar(Eigen::NumTraits<Scalar>::epsilon());
  if (!(A(0, 0) > Scalar(0)) || !(minor2 > tiny * A(0, 0) * A(1, 1)) ||
      !(det > tiny * A(0, 0) * A(1, 1) * A(2, 2)))
    return false;
  const Scalar s = Scalar(1) / det;
  inv(0, 0) = c00 * s;
  inv(0, 1) = inv(1, 0) = c01 * s;
  inv(0, 2) = inv(2, 0) = c02 * s;
  inv(1, 1) = (A(0, 0) * A(2, 2) - A(0, 2) * A(0, 2)) * s;
  inv(1, 2) = inv(2, 1) = (A(0, 2) * A(0, 1) - A(0, 0) * A(1, 2)) * s;
  inv(2, 2) = minor2 * s;
  return true;
}

/// O1, rotary part: P_i = β_i (I₃ − u_i u_iᵀ) with β_i = I_i / l_i², the rotary inertia of
/// link i as a 3×3 matrix on its rod vector (J_iᵀ P_i J_i = diag(I_i cos²ψ_i, I_i, 0), the
/// rotary part of M3). factorMass forms P_i; forwardDynamicsRecursive applies it to α_i.
template <typename Scalar, int N>
Scalar rotaryRodCoefficient(const ModelTpl<Scalar, N>& model, const DataTpl<Scalar, N>& data, int i) {
  const Scalar& l = data.length[i];
  return model.link(i).inertia / (l * l);
}

/// O3: solves K a = z for rod accelerations a with the factor of factorMass: z in
/// data.fd_rhs (overwritten), a out in data.fd_sol. Two O(n) sweeps.
template <typename Scalar, int N>
void solveRodSystem(const ModelTpl<Scalar, N>& model, DataTpl<Scalar, N>& data) {
  const int n = model.nlinks();
  // Distal-point right-hand side Aᵀ z: rhs_i = z_i − Σ_{children} z_c (parents first, so each
  // child's z is subtracted before it changes itself).
  for (int i = 0; i < n; ++i) {
    const int p = model.parent(i);
    if (p != kBase) data.fd_rhs.col(p) -= data.fd_rhs.col(i);
  }
  // Leaves to root: forward elimination, rhs_p −= C_i D_i⁻¹ rhs_i.
  for (int i = n - 1; i >= 0; --i) {
    const int p = model.parent(i);
    if (p != kBase)
      data.fd_rhs.col(p) -= data.fd_coupling.template block<3, 3>(0, 3 * i) *
                            (data.fd_pivot_inv.template block<3, 3>(0, 3 * i) * data.fd_rhs.col(i));
  }
  // Root to leaves: distal-point accelerations v_i = D_i⁻¹ (rhs_i − C_i v_p).
  for (int i = 0; i < n; ++i) {
    const int p = model.parent(i);
    if (p != kBase) data.fd_rhs.col(i) -= data.fd_coupling.template block<3, 3>(0, 3 * i) * data.fd_sol.col(p);
    data.fd_sol.col(i) = data.fd_pivot_inv.template block<3, 3>(0, 3 * i) * data.fd_rhs.col(i);
  }
  // Rod accelerations a_i = v_i − v_parent (children first: v_parent is still in place).
  for (int i = n - 1; i >= 0; --i) {
    const int p = model.parent(i);
    if (p != kBase) data.fd_sol.col(i) -= data.fd_sol.col(p);
  }
}

/// O1: the tree-structured K' in distal-point velocities at the frames in data: its 3×3
/// diagonal blocks D_i (before elimination) into data.fd_pivot_inv, its couplings C_i to the
/// parent into data.fd_coupling. factorMass eliminates it; the simulator's solver with rigid
/// and prescribed lengths does too (sim/constrained.hpp).
template <typename Scalar, int N>
void assembleRodSystem(const ModelTpl<Scalar, N>& model, DataTpl<Scalar, N>& data) {
  using Matrix3 = Eigen::Matrix<Scalar, 3, 3>;
  const int n = model.nlinks();
  for (int i = 0; i < n; ++i) data.fd_pivot_inv.template block<3, 3>(0, 3 * i).setZero();
  // O1: link i's kinetic energy ½ m |(1 − n) ḋ_p + n ḋ_i|² + ½ ṙᵀ P ṙ adds m n² I + P to
  // (i, i), m (1 − n)² I + P to (p, p) and C_i = m n (1 − n) I − P to (i, p).
  for (int i = 0; i < n; ++i) {
    const auto& L = model.link(i);
    const Matrix3 P = rotaryRodCoefficient(model, data, i) *
                      (Matrix3::Identity() - data.u.col(i) * data.u.col(i).transpose());  // O1, P_i
    const Scalar nn = L.com_ratio, mm = L.mass, rest = Scalar(1) - nn;
    data.fd_pivot_inv.template block<3, 3>(0, 3 * i) += P;
    data.fd_pivot_inv.template block<3, 3>(0, 3 * i).diagonal().array() += mm * nn * nn;
    const int p = model.parent(i);
    if (p != kBase) {
      data.fd_pivot_inv.template block<3, 3>(0, 3 * p) += P;
      data.fd_pivot_inv.template block<3, 3>(0, 3 * p).diagonal().array() += mm * rest * rest;
      data.fd_coupling.template block<3, 3>(0, 3 * i) = -P;
      data.fd_coupling.template block<3, 3>(0, 3 * i).diagonal().array() += mm * nn * rest;
    }
  }
}

}  // namespace detail

namespace detail {

/// O2 on the blocks assembled by assembleRodSystem (possibly with terms added to them, as
/// the simulator's Krylov preconditioner does, sim/krylov.hpp): leaves to root,
/// D_p −= C_i D_i⁻¹ C_i (C_i symmetric), keeping D_i⁻¹ in data.fd_pivot_inv. Sets and
/// returns data.mass_factor_info (NumericalIssue if a pivot is not positive definite).
template <typename Scalar, int N>
Eigen::ComputationInfo eliminateRodSystem(const ModelTpl<Scalar, N>& model, DataTpl<Scalar, N>& data) {
  using Matrix3 = Eigen::Matrix<Scalar, 3, 3>;
  data.mass_factor_info = Eigen::Success;
  for (int i = model.nlinks() - 1; i >= 0; --i) {
    Matrix3 inv;
    if (!invertSpd3(Matrix3(data.fd_pivot_inv.template block<3, 3>(0, 3 * i)), inv)) {
      data.mass_factor_info = Eigen::NumericalIssue;
      return data.mass_factor_info;
    }
    data.fd_pivot_inv.template block<3, 3>(0, 3 * i) = inv;
    const int p = model.parent(i);
    if (p != kBase) {
      const Matrix3 C = data.fd_coupling.template block<3, 3>(0, 3 * i);
      data.fd_pivot_inv.template block<3, 3>(0, 3 * p) -= C * inv * C;
    }
  }
  return data.mass_factor_info;
}

}  // namespace detail

/// Factors M(q) = Bᵀ K B in O(n) at the frames in data (computeFrames first): in distal-point
/// velocities K becomes the tree-structured K' (rule O1, docs/model.md §8.2), whose 3×3 pivots
/// are inverted leaves to root without fill-in (rule O2). Keeps D_i⁻¹ in data.fd_pivot_inv and
/// the couplings C_i in data.fd_coupling. Sets and returns data.mass_factor_info:
/// NumericalIssue if a pivot is not positive definite (cos ψ_i = 0, l_i = 0, or a singular model).
template <typename Scalar, int N>
Eigen::ComputationInfo factorMass(const ModelTpl<Scalar, N>& model, DataTpl<Scalar, N>& data) {
  detail::checkData(model, data);
  detail::assembleRodSystem(model, data);    // O1
  return detail::eliminateRodSystem(model, data);  // O2
}

/// x = M(q)⁻¹ b in O(n) with the factor of factorMass (same q), rule O3: z_i = J_i⁻ᵀ b_i (J4),
/// the rod system, x_i = J_i⁻¹ a_i (J3). Allocation-free.
template <typename Scalar, int N, typename RhsVector, typename OutVector>
void solveMass(const ModelTpl<Scalar, N>& model, DataTpl<Scalar, N>& data,
               const Eigen::MatrixBase<RhsVector>& b, const Eigen::MatrixBase<OutVector>& x) {
  detail::checkVector(model, b);
  detail::checkVector(model, x);
  for (int i = 0; i < model.nlinks(); ++i) data.fd_rhs.col(i) = rodJacobianInverseTransposeTimes(model, data, i, b);
  detail::solveRodSystem(model, data);
  for (int i = 0; i < model.nlinks(); ++i) rodJacobianInverseTimes(model, data, i, data.fd_sol.col(i), x);
}

}  // namespace exodyn
