// exodyn — the reusable workspace of the algorithms (Pinocchio's Model/Data split).
#pragma once

#include <Eigen/Cholesky>
#include <Eigen/Core>

#include "exodyn/model.hpp"

namespace exodyn {

/// When DataTpl allocates its dense workspace, the 3n × 3n mass matrix M and its Cholesky
/// factor llt (docs/api.md, "Data"): only massMatrix, computeAllTerms, forwardDynamics and
/// the simulator's dense path use them; every other algorithm is O(n) in time and memory.
enum class DenseWorkspace {
  Auto,      ///< Eager up to kDenseEagerLinks links, OnDemand above (the default)
  Eager,     ///< allocated by the constructor: no algorithm allocates afterwards
  OnDemand,  ///< empty (data.M.size() == 0) until the first dense algorithm sizes it
};

/// Up to this many links DenseWorkspace::Auto allocates M with the rest of Data (at most
/// 384 × 384 doubles, 1.2 MB): the range in which the dense forward dynamics is
/// allocation-free anyway.
constexpr int kDenseEagerLinks = 128;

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

  /// Mass matrix (mass_matrix.hpp). Dynamic size: empty until massMatrix / computeAllTerms /
  /// forwardDynamics first sizes it when the workspace is on demand (DenseWorkspace).
  MatrixQ M;
  VectorQ coriolis, gravity, elastic, damping, h;  ///< terms of h(q, q̇)
  VectorQ tau;  ///< output of inverseDynamics
  VectorQ qdd;  ///< output of forwardDynamics
  Eigen::LLT<MatrixQ> llt;  ///< Cholesky factor of M (forwardDynamics; sized with M or at its first use)

  /// True when this workspace was made for `model` (same number of links). The algorithms
  /// assert it in debug builds (EXODYN_ASSERT).
  bool fits(const Model& model) const { return u.cols() == model.nlinks(); }

  /// True when this workspace holds a dense M for `model` (always for a fixed size).
  bool hasDense(const Model& model) const { return M.rows() == model.nq(); }

  /// Sizes the dense workspace (M, zero) if it is not yet: the one allocation of an on-demand
  /// workspace, made by the first dense algorithm (massMatrixFromFrames).
  void allocateDense(const Model& model) {
    if (!hasDense(model)) M.setZero(model.nq(), model.nq());
  }

  // The factor is constructed in place at its size (LLT(Index) preallocates; assigning one
  // would copy its not-yet-set info()); on demand it is sized by its first compute().
  explicit DataTpl(const Model& model, DenseWorkspace dense = DenseWorkspace::Auto)
      : llt(eager(model, dense) ? model.nq() : 0) {
    resize(model.nlinks());
    if (eager(model, dense)) M.setZero(model.nq(), model.nq());
  }

 private:
  static bool eager(const Model& model, DenseWorkspace dense) {
    return N != Eigen::Dynamic || dense == DenseWorkspace::Eager ||
           (dense == DenseWorkspace::Auto && model.nlinks() <= kDenseEagerLinks);
  }
  void resize(int n) {
    for (VectorN* v : {&cos_phi, &sin_phi, &cos_psi, &sin_psi, &length}) v->setZero(n);
    for (Matrix3N* m : {&u, &e_phi, &e_psi, &joint, &distal, &com, &joint_velocity,
                        &distal_velocity, &com_velocity, &rod_velocity, &alpha,
                        &rod_acceleration, &mu_sum, &prefix, &subtree, &fd_rhs, &fd_sol})
      m->setZero(3, n);
    fd_pivot_inv.setZero(3, 3 * n);
    fd_coupling.setZero(3, 3 * n);
    for (VectorQ* v : {&coriolis, &gravity, &elastic, &damping, &h, &tau, &qdd}) v->setZero(3 * n);
  }
};

using Data = DataTpl<double>;

}  // namespace exodyn
