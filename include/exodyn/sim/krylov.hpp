// exodyn — the preconditioner of BDF's matrix-free Newton–Krylov solve
// (docs/simulation.md §5.4): O(n) per setup and per solve, O(n) memory.
//
// CVODE's BDF solves (I − γJ) x = r at every Newton iteration, J = ∂f/∂y of the state
// y = [q_f; q̇_f] (docs/simulation.md §1), f = [q̇_f; q̈_f]:
//
//   J = [[0, I], [A, B]],   A = ∂q̈_f/∂q_f,   B = ∂q̈_f/∂q̇_f.
//
// GMRES needs only products J v (CVODE's difference quotient: one right-hand side each), and
// converges in a few iterations when preconditioned by the stiff part of J. That part is the
// elastic forces with large gains: the axial springs and dampers (k_i, c_i on l_i, S1, S2)
// and the PD torques on the absolute angles (kp, kd on φ_i, ψ_i, docs/simulation.md §2.3),
// all diagonal in q: A ≈ −M_ff⁻¹ K, B ≈ −M_ff⁻¹ C. Then (I − γJ) x = r, x = [x1; x2], is
//
//   x1 − γ x2 = r1,   x2 + γ M_ff⁻¹ (C x2 + K x1) = r2
//   ⇒ (M_ff + S) x2 = M_ff r2 − γ K r1,   S = γ C + γ² K,
//   ⇒ x2 = r2 − (M_ff + S)⁻¹ (S r2 + γ K r1),   x1 = r1 + γ x2,
//
// exact for a linear spring-mass system, one solve with M_ff + S. That solve is O(n): with
// J_i the rod Jacobian (J1), a diagonal s on link i's coordinates is the rod-vector term
// J_i⁻ᵀ diag(s) J_i⁻¹ = s_φ w_φ w_φᵀ + s_ψ w_ψ w_ψᵀ + s_l u uᵀ (w_φ = e_φ / (l cos ψ),
// w_ψ = e_ψ / l: the rows of J_i⁻¹, J3), which enters the tree-structured K' of
// docs/model.md §8.2 like the rotary term P_i of O1 — on the pivots of the link and its
// parent and, negated, on their coupling — so the factorization O2 has no fill-in. Imposed
// (rigid, prescribed) lengths are not in the state: (M_ff + S)⁻¹ is the free block of
// (M + S + Λ Σ_p e_p e_pᵀ)⁻¹ as Λ → ∞; a penalty Λ of kImposedPenalty times the link's
// pivot scale leaves a relative error of about 1/kImposedPenalty, which GMRES removes.
//
// Eigen only (the SUNDIALS glue is in sim/integrators.hpp and sim/simulator.hpp).
#pragma once

#include <Eigen/Core>

#include <vector>

#include "exodyn/data.hpp"
#include "exodyn/inputs.hpp"
#include "exodyn/kinematics.hpp"
#include "exodyn/mass_solve.hpp"
#include "exodyn/model.hpp"
#include "exodyn/sim/system.hpp"

namespace exodyn {
namespace sim {

class AxialPreconditioner {
 public:
  using Matrix3 = Eigen::Matrix3d;
  /// The penalty on imposed lengths, relative to the trace of the link's pivot of K'.
  static constexpr double kImposedPenalty = 1e4;

  /// For `sys`'s model and inputs (read once: gains, springs, dampers, imposed links). Its
  /// own Data: the right-hand side's factorization of M is left alone.
  explicit AxialPreconditioner(SimulationSystem& sys) : sys_(sys), data_(sys.model()) {
    const Model& m = sys.model();
    const int n = m.nlinks(), nq = m.nq();
    k_.setZero(nq);
    c_.setZero(nq);
    b_.setZero(nq);
    x_.setZero(nq);
    imposed_.assign(static_cast<std::size_t>(n), false);
    for (int i = 0; i < n; ++i) {
      const LinkInputs& in = sys.inputs()[static_cast<std::size_t>(i)];
      auto gains = [&](const Torque& torque, int r) {  // M = kp (ref − angle) + kd (ref' − rate)
        if (torque.kind != Torque::Kind::PD) return;
        k_[r] = torque.kp;
        c_[r] = torque.kd;
      };
      gains(in.torque_phi, m.idxPhi(i));
      gains(in.torque_psi, m.idxPsi(i));
      imposed_[static_cast<std::size_t>(i)] = sys.prescribed(i);
      if (!sys.prescribed(i)) {
        k_[m.idxLength(i)] = m.link(i).stiffness;  // S1: ∂F/∂l = −k
        c_[m.idxLength(i)] = m.link(i).damping;    // S2: ∂F/∂l̇ = −c
      }
    }
  }

  /// At the state (t, y): the frames and K' (O1), then the factor of M + S(γ). False if a
  /// pivot is not positive definite (CVODE then retries with a smaller step).
  bool setup(double t, const double* y, double gamma) {
    sys_.expand(t, y);
    computeFrames(sys_.model(), data_, sys_.q());
    exodyn::detail::assembleRodSystem(sys_.model(), data_);  // O1
    pivot0_ = data_.fd_pivot_inv;
    coupling0_ = data_.fd_coupling;
    ++setups_;
    return factor(gamma);
  }

  /// z = P⁻¹ r (state vectors of 2 nf): the formula above. Refactors first if CVODE's γ
  /// changed since the last setup (O(n), the frames kept). False if that fails.
  bool solve(const double* r, double* z, double gamma) {
    if (gamma != gamma_ && !factor(gamma)) return false;
    const std::vector<int>& free = sys_.freeCoordinates();
    const int nf = static_cast<int>(free.size());
    for (int k = 0; k < nf; ++k) {
      const int q = free[static_cast<std::size_t>(k)];
      const double s = gamma * c_[q] + gamma * gamma * k_[q];
      b_[q] = s * r[nf + k] + gamma * k_[q] * r[k];
    }
    solveMass(sys_.model(), data_, b_, x_);
    for (int k = 0; k < nf; ++k) {
      const int q = free[static_cast<std::size_t>(k)];
      z[nf + k] = r[nf + k] - x_[q];
      z[k] = r[k] + gamma * z[nf + k];
    }
    return true;
  }

  long setups() const { return setups_; }

 private:
  /// M + S(γ) (+ the penalty on imposed lengths) factored from the saved K' (O2).
  bool factor(double gamma) {
    const Model& m = sys_.model();
    data_.fd_pivot_inv = pivot0_;
    data_.fd_coupling = coupling0_;
    for (int i = 0; i < m.nlinks(); ++i) {
      const double g2 = gamma * gamma;
      const int f = m.idxPhi(i), p = m.idxPsi(i), r = m.idxLength(i);
      const double s_phi = gamma * c_[f] + g2 * k_[f], s_psi = gamma * c_[p] + g2 * k_[p];
      const double s_l = imposed_[static_cast<std::size_t>(i)]
                             ? kImposedPenalty * pivot0_.block<3, 3>(0, 3 * i).trace()
                             : gamma * c_[r] + g2 * k_[r];
      if (s_phi == 0.0 && s_psi == 0.0 && s_l == 0.0) continue;
      const double l = data_.length[i];
      const Eigen::Vector3d w_phi = data_.e_phi.col(i) / (l * data_.cos_psi[i]);  // J3's rows
      const Eigen::Vector3d w_psi = data_.e_psi.col(i) / l;
      const Matrix3 S = s_phi * w_phi * w_phi.transpose() + s_psi * w_psi * w_psi.transpose() +
                        s_l * data_.u.col(i) * data_.u.col(i).transpose();
      // Like P_i in O1: a term on the rod vector d_i − d_parent.
      data_.fd_pivot_inv.block<3, 3>(0, 3 * i) += S;
      const int parent = m.parent(i);
      if (parent != kBase) {
        data_.fd_pivot_inv.block<3, 3>(0, 3 * parent) += S;
        data_.fd_coupling.block<3, 3>(0, 3 * i) -= S;
      }
    }
    gamma_ = gamma;
    return exodyn::detail::eliminateRodSystem(m, data_) == Eigen::Success;  // O2
  }

  SimulationSystem& sys_;
  Data data_;
  Eigen::VectorXd k_, c_, b_, x_;  ///< per coordinate of q: gains K, C; work vectors
  std::vector<bool> imposed_;
  Eigen::Matrix<double, 3, Eigen::Dynamic> pivot0_, coupling0_;  ///< K' at the last setup
  double gamma_ = -1.0;
  long setups_ = 0;
};

}  // namespace sim
}  // namespace exodyn
