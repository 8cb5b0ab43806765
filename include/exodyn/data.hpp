// exodyn — the reusable workspace of the algorithms (Pinocchio's Model/Data split).
#pragma once

#include <Eigen/Cholesky>
#include <Eigen/Core>

#include "exodyn/model.hpp"

namespace exodyn {

/// Everything the algorithms compute, preallocated once from a model, so that
/// every algorithm runs without heap allocation afterwards (docs/api.md).
///
/// Per-link quantities are stored column-wise (column i = link i).
template <typename Scalar_, int N = Eigen::Dynamic>
struct DataTpl {
  using Scalar = Scalar_;
  static constexpr int Links = N;
  static constexpr int Dofs = dofsOf(N);
  using Model = ModelTpl<Scalar, N>;
  using VectorN = Eigen::Matrix<Scalar, N, 1>;
  using Matrix3N = Eigen::Matrix<Scalar, 3, N>;
  using VectorQ = Eigen::Matrix<Scalar, Dofs, 1>;
  using MatrixQ = Eigen::Matrix<Scalar, Dofs, Dofs>;

  // Link frames (docs/model.md §1): u = rod direction, e_phi = ∂u/∂φ / cos ψ, e_psi = ∂u/∂ψ.
  VectorN cos_phi, sin_phi, cos_psi, sin_psi, length;
  Matrix3N u, e_phi, e_psi;

  // Kinematics (kinematics.hpp): proximal joint p_i, distal end d_i, COM c_i and their velocities;
  // rod_velocity ṙ_i = d/dt (l_i u_i) = J_i q̇_i (rule J1).
  Matrix3N joint, distal, com;
  Matrix3N joint_velocity, distal_velocity, com_velocity, rod_velocity;

  // α_i: the velocity-product part of d²/dt² (l_i u_i) (docs/model.md §4, rule C1).
  Matrix3N alpha;
  // r̈_i = J_i q̈_i + α_i, the rod accelerations (inverseDynamics, rule N2).
  Matrix3N rod_acceleration;
  // The μ-weighted sums F_i = Σ_j μ_ij X_j (rule N1) and their two work arrays: the sums
  // over ancestors (prefix) and over subtrees (subtree).
  Matrix3N mu_sum, prefix, subtree;

  // O(n) factorization and forward dynamics (docs/model.md §8.2): right-hand sides and
  // solutions in distal-point coordinates (rule O3), and the 3×3 blocks of the
  // tree-structured matrix K' (rule O1), stored side by side: fd_pivot_inv holds the
  // inverted pivots D_i⁻¹ after factorMass (rule O2), fd_coupling the couplings C_i to the parent.
  Matrix3N fd_rhs, fd_sol;
  Eigen::Matrix<Scalar, 3, Dofs> fd_pivot_inv, fd_coupling;
  /// Success, or NumericalIssue when the last factorization of M failed (factorMass,
  /// forwardDynamics, forwardDynamicsRecursive: then data.qdd is NaN). One convention for both
  /// forward dynamics.
  Eigen::ComputationInfo mass_factor_info = Eigen::Success;

  MatrixQ M;  ///< mass matrix (mass_matrix.hpp)
  VectorQ coriolis, gravity, elastic, damping, h;  ///< terms of h(q, q̇)
  VectorQ tau;  ///< output of inverseDynamics
  VectorQ qdd;  ///< output of forwardDynamics
  Eigen::LLT<MatrixQ> llt;  ///< Cholesky factor of M (forwardDynamics)

  /// True when this workspace was made for `model` (same number of links). The algorithms
  /// assert it in debug builds (EXODYN_ASSERT).
  bool fits(const Model& model) const { return u.cols() == model.nlinks(); }

  // The factor is constructed in place at its size (LLT(Index) preallocates; assigning one
  // would copy its not-yet-set info()).
  explicit DataTpl(const Model& model) : llt(model.nq()) { resize(model.nlinks()); }

 private:
  void resize(int n) {
    for (VectorN* v : {&cos_phi, &sin_phi, &cos_psi, &sin_psi, &length}) v->setZero(n);
    for (Matrix3N* m : {&u, &e_phi, &e_psi, &joint, &distal, &com, &joint_velocity,
                        &distal_velocity, &com_velocity, &rod_velocity, &alpha,
                        &rod_acceleration, &mu_sum, &prefix, &subtree, &fd_rhs, &fd_sol})
      m->setZero(3, n);
    fd_pivot_inv.setZero(3, 3 * n);
    fd_coupling.setZero(3, 3 * n);
    M.setZero(3 * n, 3 * n);
    for (VectorQ* v : {&coriolis, &gravity, &elastic, &damping, &h, &tau, &qdd}) v->setZero(3 * n);
  }
};

using Data = DataTpl<double>;

}  // namespace exodyn
