// exodyn — forward dynamics with imposed lengths (rigid or prescribed links) in O(n), and
// the forces that impose them (docs/simulation.md §3.1).
//
// Eigen only. The O(n) factorization of docs/model.md §8.2 eliminates the tree-structured
// system K' v = rhs in distal-point accelerations v leaves to root. A link i whose length
// is imposed constrains its rod acceleration a_i = v_i − v_parent along its axis u_i:
// uᵀ a_i = c_i = uᵀ α_i + l̈_i (l̈_i = 0 for a rigid link). With T_i = [e_φ, e_ψ] (an
// orthonormal basis of the plane ⊥ u_i), v_i = v_p + c_i u_i + T_i w_i, and the 2 unknowns
// w_i are eliminated instead of the 3 of v_i: with the link's reduced pivot D and coupling
// C, E = D + C, G = TᵀDT (2 × 2), Π = T G⁻¹ Tᵀ, A = I − ΠD, B = I − ΠE,
//
//   D_p += E − E Π E + C,      rhs_p += Bᵀ rhs_i − c_i E A u_i,      v_i = B v_p + c_i A u_i + Π rhs_i
//
// (D_p += DA + AᵀC + CA − CΠC written with E; C and D are symmetric),
//
// (the constrained minimum of the quadratic form, exact). The force along the rod that
// imposes the length is the residual of the link's own row, F_i = uᵀ (D v_i + C v_p − rhs_i):
// what a prescribed link's actuator applies (docs/simulation.md §3.2). No solve per imposed
// link (the former path solved M s_p = e_p once per prescribed link, O(n n_p)).
#pragma once

#include <Eigen/Core>

#include <vector>

#include "exodyn/data.hpp"
#include "exodyn/dynamics.hpp"
#include "exodyn/mass_solve.hpp"
#include "exodyn/model.hpp"
#include "exodyn/rod_jacobian.hpp"

namespace exodyn {
namespace sim {

class ConstrainedDynamics {
 public:
  using Matrix3 = Eigen::Matrix3d;
  using Vector3 = Eigen::Vector3d;

  ConstrainedDynamics() = default;
  /// imposed[i]: link i's length is imposed (its acceleration given to solve()).
  ConstrainedDynamics(const Model& model, const std::vector<bool>& imposed) : imposed_(imposed) {
    const Eigen::Index n = model.nlinks();
    D_.setZero(3, 3 * n);
    B_.setZero(3, 3 * n);
    au_.setZero(3, n);
    wu_.setZero(3, n);
    c_.setZero(n);
  }

  /// q̈ into data.qdd at (q, q̇, Q), with the imposed lengths' accelerations lddot[i] (read
  /// for imposed links only; their Q rows are the other inputs' share), and the imposing
  /// forces into force[i] (imposed links; others untouched). False if a pivot is not positive
  /// definite (cos ψ = 0, l = 0, a singular model).
  template <typename ForceOut>
  bool forward(const Model& model, Data& data, const Eigen::VectorXd& q, const Eigen::VectorXd& qd,
               const Eigen::VectorXd& Q, const Eigen::VectorXd& lddot, ForceOut& force) {
    computeFrames(model, data, q);
    if (!factor(model, data)) return false;
    computeAlpha(model, data, qd);
    exodyn::detail::rodForces(model, data, qd, Q);  // O4: z_i into data.fd_rhs
    const int n = model.nlinks();
    for (int i = 0; i < n; ++i)
      if (imposed_[static_cast<std::size_t>(i)])
        c_[i] = data.u.col(i).dot(data.alpha.col(i)) + lddot[model.idxLength(i)];
    solve(model, data, force);
    for (int i = 0; i < n; ++i)
      rodJacobianInverseTimes(model, data, i, data.fd_sol.col(i) - data.alpha.col(i), data.qdd);  // O5, J3
    for (int i = 0; i < n; ++i)
      if (imposed_[static_cast<std::size_t>(i)]) data.qdd[model.idxLength(i)] = lddot[model.idxLength(i)];
    return true;
  }

  /// With the factor of the last forward() (same q, the frames in data): x with M x = b on
  /// the free rows and x_p = xdd[l_p] on the imposed rows, the residuals of the imposed rows
  /// (M x − b)_{l_p} into force[i] — forward()'s solve without the bias: z_i = J_i⁻ᵀ b_i (J4),
  /// c_i = ẍ_p (uᵀ J_i x_i = x_{l_i}), x_i = J_i⁻¹ v_i (J3). Overwrites data.fd_rhs, fd_sol.
  template <typename ForceOut>
  void solveFactored(const Model& model, Data& data, const Eigen::VectorXd& b, const Eigen::VectorXd& xdd,
                     Eigen::VectorXd& x, ForceOut& force) {
    const int n = model.nlinks();
    for (int i = 0; i < n; ++i) {
      data.fd_rhs.col(i) = rodJacobianInverseTransposeTimes(model, data, i, b);
      if (imposed_[static_cast<std::size_t>(i)]) c_[i] = xdd[model.idxLength(i)];
    }
    solve(model, data, force);
    for (int i = 0; i < n; ++i) rodJacobianInverseTimes(model, data, i, data.fd_sol.col(i), x);
    for (int i = 0; i < n; ++i)
      if (imposed_[static_cast<std::size_t>(i)]) x[model.idxLength(i)] = xdd[model.idxLength(i)];
  }

 private:
  /// Leaves to root: free links' pivots inverted (rule O2), imposed links' reduced as above.
  bool factor(const Model& model, Data& data) {
    exodyn::detail::assembleRodSystem(model, data);  // O1
    const int n = model.nlinks();
    data.mass_factor_info = Eigen::NumericalIssue;
    for (int i = n - 1; i >= 0; --i) {
      const int p = model.parent(i);
      const Matrix3 D = data.fd_pivot_inv.block<3, 3>(0, 3 * i);
      const Matrix3 C = p != kBase ? Matrix3(data.fd_coupling.block<3, 3>(0, 3 * i)) : Matrix3::Zero();
      if (!imposed_[static_cast<std::size_t>(i)]) {
        Matrix3 inv;
        if (!exodyn::detail::invertSpd3(D, inv)) return false;
        data.fd_pivot_inv.block<3, 3>(0, 3 * i) = inv;
        if (p != kBase) data.fd_pivot_inv.block<3, 3>(0, 3 * p) -= C * inv * C;
        continue;
      }
      Eigen::Matrix<double, 3, 2> T;
      T.col(0) = data.e_phi.col(i);
      T.col(1) = data.e_psi.col(i);
      const Eigen::Matrix2d G = T.transpose() * D * T;
      const double det = G(0, 0) * G(1, 1) - G(0, 1) * G(1, 0);
      if (!(G(0, 0) > 0) || !(det > 450 * Eigen::NumTraits<double>::epsilon() * G(0, 0) * G(1, 1))) return false;
      Eigen::Matrix2d Ginv;
      Ginv << G(1, 1), -G(0, 1), -G(1, 0), G(0, 0);
      Ginv /= det;
      const Matrix3 Pi = T * Ginv * T.transpose();
      const Vector3 au = data.u.col(i) - Pi * (D * data.u.col(i));  // A u
      D_.block<3, 3>(0, 3 * i) = D;
      data.fd_pivot_inv.block<3, 3>(0, 3 * i) = Pi;
      au_.col(i) = au;
      if (p == kBase) continue;  // v_p = 0: B and E A u are not used
      const Matrix3 E = D + C;
      const Matrix3 W = Pi * E;
      B_.block<3, 3>(0, 3 * i) = Matrix3::Identity() - W;
      wu_.col(i) = E * au;
      data.fd_pivot_inv.block<3, 3>(0, 3 * p) += E + C - E * W;
    }
    data.mass_factor_info = Eigen::Success;
    return true;
  }

  /// data.fd_rhs (z) → data.fd_sol (rod accelerations a), the imposing forces into force.
  template <typename ForceOut>
  void solve(const Model& model, Data& data, ForceOut& force) {
    const int n = model.nlinks();
    auto& rhs = data.fd_rhs;
    auto& v = data.fd_sol;
    // Distal-point right-hand side (as solveRodSystem): rhs_i = z_i − Σ_children z_c.
    for (int i = 0; i < n; ++i)
      if (model.parent(i) != kBase) rhs.col(model.parent(i)) -= rhs.col(i);
    for (int i = n - 1; i >= 0; --i) {
      const int p = model.parent(i);
      if (p == kBase) continue;
      if (imposed_[static_cast<std::size_t>(i)])
        rhs.col(p) += B_.block<3, 3>(0, 3 * i).transpose() * rhs.col(i) - c_[i] * wu_.col(i);
      else
        rhs.col(p) -= data.fd_coupling.block<3, 3>(0, 3 * i) * (data.fd_pivot_inv.block<3, 3>(0, 3 * i) * rhs.col(i));
    }
    for (int i = 0; i < n; ++i) {
      const int p = model.parent(i);
      const auto Pinv = data.fd_pivot_inv.block<3, 3>(0, 3 * i);
      if (!imposed_[static_cast<std::size_t>(i)]) {
        if (p != kBase) rhs.col(i) -= data.fd_coupling.block<3, 3>(0, 3 * i) * v.col(p);
        v.col(i) = Pinv * rhs.col(i);
        continue;
      }
      Vector3 vi = c_[i] * au_.col(i) + Pinv * rhs.col(i);
      Vector3 residual = D_.block<3, 3>(0, 3 * i) * vi - rhs.col(i);
      if (p != kBase) {
        vi += B_.block<3, 3>(0, 3 * i) * v.col(p);
        residual = D_.block<3, 3>(0, 3 * i) * vi + data.fd_coupling.block<3, 3>(0, 3 * i) * v.col(p) - rhs.col(i);
      }
      v.col(i) = vi;
      force[i] = data.u.col(i).dot(residual);
    }
    // Rod accelerations a_i = v_i − v_parent (children first).
    for (int i = n - 1; i >= 0; --i)
      if (model.parent(i) != kBase) v.col(i) -= v.col(model.parent(i));
  }

  std::vector<bool> imposed_;
  Eigen::Matrix3Xd D_, B_, au_, wu_;
  Eigen::VectorXd c_;
};

}  // namespace sim
}  // namespace exodyn
