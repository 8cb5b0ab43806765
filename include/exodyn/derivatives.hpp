// exodyn — analytic derivatives of the inverse and forward dynamics with respect to the
// state and to the model's parameters, and the inertial-parameter regressor
// (docs/model.md §14, rules D1–D6; docs/api.md "Derivatives").
//
// Pinocchio-style: free functions of (model, data, ddata, …) with data the ordinary Data
// workspace and ddata a DerivativeDataTpl holding the outputs and the per-link partials;
// allocation-free once both are constructed (data with its dense M for the inverse
// dynamics' ∂Q/∂q̈ = M).
//
// Structure (§14): with absolute coordinates a link's rod acceleration a_j, its Jacobian J_j
// and its own terms depend on its own coordinates only, and μ_ij on the parameters only, so
//   ∂Q_i/∂q_j = μ_ij J_iᵀ ∂a_j/∂q_j + δ_ij D_i     (D_i: D2 of F_i − γ_i g, D4, D5),
// a column of ∂Q/∂q touches O(depth) blocks; the full matrices are O(n · depth). The forward
// dynamics' derivatives never form M⁻¹ ∂Q/∂q densely: with M = Bᵀ K B (§8.2),
//   M⁻¹ ∂Q/∂q = B⁻¹ [A + K⁻¹ (B⁻ᵀ D − P A)]       (A = blockdiag ∂a_j/∂q_j, D = blockdiag D_j),
// whose right-hand sides are block-diagonal: K⁻¹ is applied to all columns at once by the
// O(n) factor of factorMass (O1–O3).
#pragma once

#include <Eigen/Core>

#include <limits>

#include "exodyn/data.hpp"
#include "exodyn/detail/checks.hpp"
#include "exodyn/detail/mu_sum.hpp"
#include "exodyn/dynamics.hpp"
#include "exodyn/mass_matrix.hpp"
#include "exodyn/mass_solve.hpp"
#include "exodyn/model.hpp"
#include "exodyn/rules/derivative.hpp"

namespace exodyn {

/// The outputs and work arrays of the derivatives (Pinocchio keeps them in Data; here they
/// are their own workspace, so that Data stays small for the algorithms that need none).
/// Columns of ∂/∂q and ∂/∂q̇ follow q (φ_1 … φ_n, ψ_1 … ψ_n, l_1 … l_n); columns of ∂/∂p
/// are kind-major like q: column `parameterIndex(model, link, kind)` = kind · n + link, with
/// kind a rules::LinkParameter (mass, inertia, com_ratio, rest_length, stiffness, damping);
/// the regressor's columns likewise with rules::InertialParameter (7 per link).
template <typename Scalar_, int N = Eigen::Dynamic>
struct DerivativeDataTpl {
  using Scalar = Scalar_;
  static constexpr int Dofs = dofsOf(N);
  using Model = ModelTpl<Scalar, N>;
  using MatrixQ = Eigen::Matrix<Scalar, Dofs, Dofs>;
  using MatrixQX = Eigen::Matrix<Scalar, Dofs, Eigen::Dynamic>;
  using Matrix3Q = Eigen::Matrix<Scalar, 3, Dofs>;
  using RowMatrix = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  /// The forward dynamics' outputs are row-major: the O(n) solve delivers them row by row
  /// (all columns of one coordinate at once), so they are written without a transpose.
  using RowMatrixQ = Eigen::Matrix<Scalar, Dofs, Dofs, Dofs == 1 ? Eigen::ColMajor : Eigen::RowMajor>;
  using RowMatrixQX = Eigen::Matrix<Scalar, Dofs, Eigen::Dynamic, Eigen::RowMajor>;

  // Inverse dynamics (computeInverseDynamicsDerivatives); ∂Q/∂q̈ = M is data.M.
  MatrixQ dtau_dq, dtau_dv;
  // Forward dynamics (computeForwardDynamicsDerivatives): ∂q̈/∂q, ∂q̈/∂q̇, and M⁻¹ = ∂q̈/∂Q
  // when asked for (otherwise left as it was); row-major.
  RowMatrixQ ddq_dq, ddq_dv, Minv;
  // Parameters (3n × 6n; ∂q̈/∂p row-major) and the regressor Y (3n × 7n, Q = Y π).
  MatrixQX dtau_dp, regressor;
  RowMatrixQX ddq_dp;

  // Per link j, 3 × 3 blocks side by side (columns 3j … 3j+2): ∂a_j/∂(φ_j, ψ_j, l_j) and
  // ∂a_j/∂(φ̇_j, ψ̇_j, l̇_j) in the world (D1, D3); J_j (columns l c e_φ, l e_ψ, u); the
  // link's own terms ∂Q_j/∂q_j and ∂Q_j/∂q̇_j beyond μ_jj J_jᵀ ∂a_j (D2, D4, D5), rows and
  // columns (φ, ψ, l).
  Matrix3Q acc_dq, acc_dv, jacobian, own_dq, own_dv;
  // The batched O(n) solve K X = Y (rod-vector rows 3i … 3i+2, one column per derivative):
  // right-hand sides and solutions, 3n × 9n, and L_i = C_i D_i⁻¹ of the factor.
  RowMatrix rhs, sol;
  Matrix3Q elimination;

  explicit DerivativeDataTpl(const Model& model) {
    const int n = model.nlinks(), nq = 3 * n;
    for (MatrixQ* m : {&dtau_dq, &dtau_dv}) m->setZero(nq, nq);
    for (RowMatrixQ* m : {&ddq_dq, &ddq_dv, &Minv}) m->setZero(nq, nq);
    dtau_dp.setZero(nq, rules::kLinkParameters * n);
    ddq_dp.setZero(nq, rules::kLinkParameters * n);
    regressor.setZero(nq, rules::kInertialParameters * n);
    for (Matrix3Q* m : {&acc_dq, &acc_dv, &jacobian, &own_dq, &own_dv, &elimination}) m->setZero(3, nq);
    rhs.setZero(nq, 3 * nq);
    sol.setZero(nq, 3 * nq);
  }

  bool fits(const Model& model) const { return jacobian.cols() == model.nq(); }
};

using DerivativeData = DerivativeDataTpl<double>;

/// Column of parameter `kind` (rules::LinkParameter) of link `link` in dtau_dp / ddq_dp.
template <typename Scalar, int N>
int parameterIndex(const ModelTpl<Scalar, N>& model, int link, rules::LinkParameter kind) {
  return static_cast<int>(kind) * model.nlinks() + link;
}

/// Column of base parameter `kind` (rules::InertialParameter) of link `link` in the regressor.
template <typename Scalar, int N>
int inertialParameterIndex(const ModelTpl<Scalar, N>& model, int link, rules::InertialParameter kind) {
  return static_cast<int>(kind) * model.nlinks() + link;
}

/// π (7n, regressor column order): the base parameters of every link (D6), Q = Y π.
template <typename Scalar, int N>
Eigen::Matrix<Scalar, Eigen::Dynamic, 1> inertialParameters(const ModelTpl<Scalar, N>& model) {
  Eigen::Matrix<Scalar, Eigen::Dynamic, 1> pi(rules::kInertialParameters * model.nlinks());
  for (int k = 0; k < model.nlinks(); ++k) {
    const auto& L = model.link(k);
    const rules::InertialParameters<Scalar> p =
        rules::inertialParameters(L.mass, L.inertia, L.com_ratio, L.rest_length, L.stiffness, L.damping);
    for (int t = 0; t < rules::kInertialParameters; ++t)
      pi[inertialParameterIndex(model, k, static_cast<rules::InertialParameter>(t))] = p.pi[t];
  }
  return pi;
}

namespace detail {

/// Row of coordinate r (0 = φ, 1 = ψ, 2 = l) of link i in q.
template <typename Scalar, int N>
int coordinateIndex(const ModelTpl<Scalar, N>& model, int i, int r) {
  return r == 0 ? model.idxPhi(i) : (r == 1 ? model.idxPsi(i) : model.idxLength(i));
}

/// A vector given by its components in link i's frame, in the world.
template <typename Scalar, int N>
Eigen::Matrix<Scalar, 3, 1> fromFrame(const DataTpl<Scalar, N>& data, int i, const rules::FrameComponents<Scalar>& v) {
  return v.phi * data.e_phi.col(i) + v.psi * data.e_psi.col(i) + v.u * data.u.col(i);
}

/// The per-link partials of every link (D1–D5) into ddata, at the frames, rates and
/// accelerations given and the μ-sums F_i = Σ_j μ_ij a_j in data.mu_sum.
template <typename Scalar, int N, typename TangentVector, typename AccelerationVector>
void linkPartials(const ModelTpl<Scalar, N>& model, const DataTpl<Scalar, N>& data,
                  DerivativeDataTpl<Scalar, N>& dd, const Eigen::MatrixBase<TangentVector>& qd,
                  const Eigen::MatrixBase<AccelerationVector>& qdd) {
  using Vector3 = Eigen::Matrix<Scalar, 3, 1>;
  const Vector3 g = model.gravity();
  for (int j = 0; j < model.nlinks(); ++j) {
    const auto& L = model.link(j);
    const Scalar &l = data.length[j], &c = data.cos_psi[j], &s = data.sin_psi[j];
    const int f = model.idxPhi(j), p = model.idxPsi(j), r = model.idxLength(j);
    const rules::RodAccelerationPartials<Scalar> ra = rules::rodAccelerationPartials(
        l, c, s, Scalar(qd[f]), Scalar(qd[p]), Scalar(qd[r]), Scalar(qdd[f]), Scalar(qdd[p]), Scalar(qdd[r]));  // D3
    // ∂a/∂q in the world: the frame's turn (D1) plus the components' partials (D3).
    const rules::FrameComponents<Scalar> turn_psi = rules::frameTurnPsi(ra.a);
    dd.acc_dq.col(3 * j) = fromFrame(data, j, rules::frameTurnPhi(ra.a, c, s));
    dd.acc_dq.col(3 * j + 1) = fromFrame(data, j, {ra.d_psi.phi + turn_psi.phi, ra.d_psi.psi + turn_psi.psi,
                                                   ra.d_psi.u + turn_psi.u});
    dd.acc_dq.col(3 * j + 2) = fromFrame(data, j, ra.d_l);
    for (int k = 0; k < 3; ++k) dd.acc_dv.col(3 * j + k) = fromFrame(data, j, ra.d_rate[k]);
    dd.jacobian.col(3 * j) = (l * c) * data.e_phi.col(j);  // J_j (J1)
    dd.jacobian.col(3 * j + 1) = l * data.e_psi.col(j);
    dd.jacobian.col(3 * j + 2) = data.u.col(j);
    // The link's own terms: Q_j ∋ J_jᵀ (F_j − γ_j g) (C3/N2 and G1) at a fixed F (D2), the
    // rotary terms (D4), the spring and damper (D5).
    const Vector3 F = data.mu_sum.col(j) - model.gamma(j) * g;
    const rules::FrameComponents<Scalar> fc = {data.e_phi.col(j).dot(F), data.e_psi.col(j).dot(F),
                                               data.u.col(j).dot(F)};
    const rules::Block3<Scalar> h = rules::jacobianTransposePartials(l, c, s, fc);  // D2
    const rules::RotaryPartials<Scalar> rot =
        rules::rotaryPartials(L.inertia, c, s, Scalar(qd[f]), Scalar(qd[p]), Scalar(qdd[f]), Scalar(qdd[p]));  // D4
    const rules::AxialPartials<Scalar> ax =
        rules::axialPartials(L.stiffness, L.damping, l, L.rest_length, Scalar(qd[r]));  // D5
    auto own_q = dd.own_dq.template block<3, 3>(0, 3 * j);
    auto own_v = dd.own_dv.template block<3, 3>(0, 3 * j);
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b) own_q(a, b) = h.m[a][b];
    own_q(0, 1) += rot.d_psi.phi;
    own_q(1, 1) += rot.d_psi.psi;
    own_q(2, 2) += ax.d_length;
    own_v.setZero();
    own_v(0, 0) = rot.d_phi_rate.phi;
    own_v(1, 0) = rot.d_phi_rate.psi;
    own_v(0, 1) = rot.d_psi_rate.phi;
    own_v(1, 1) = rot.d_psi_rate.psi;
    own_v(2, 2) = ax.d_length_rate;
  }
}

/// Three rows at once: d_r = A(r, ·) · (s_0, s_1, s_2) (assign) or d_r −= it, r = 0, 1, 2, over
/// m columns — one pass over the columns, each source value loaded once. The six rows must
/// not overlap (EIGEN_RESTRICT: the loops vectorize without alias checks).
template <typename Scalar>
void applyRows3(const Eigen::Matrix<Scalar, 3, 3>& A, const Scalar* EIGEN_RESTRICT s0,
                const Scalar* EIGEN_RESTRICT s1, const Scalar* EIGEN_RESTRICT s2, Scalar* EIGEN_RESTRICT d0,
                Scalar* EIGEN_RESTRICT d1, Scalar* EIGEN_RESTRICT d2, int m, bool assign) {
  const Scalar a00 = A(0, 0), a01 = A(0, 1), a02 = A(0, 2), a10 = A(1, 0), a11 = A(1, 1), a12 = A(1, 2),
               a20 = A(2, 0), a21 = A(2, 1), a22 = A(2, 2);
  if (assign) {
    for (int c = 0; c < m; ++c) {
      const Scalar x0 = s0[c], x1 = s1[c], x2 = s2[c];
      d0[c] = a00 * x0 + a01 * x1 + a02 * x2;
      d1[c] = a10 * x0 + a11 * x1 + a12 * x2;
      d2[c] = a20 * x0 + a21 * x1 + a22 * x2;
    }
  } else {
    for (int c = 0; c < m; ++c) {
      const Scalar x0 = s0[c], x1 = s1[c], x2 = s2[c];
      d0[c] -= a00 * x0 + a01 * x1 + a02 * x2;
      d1[c] -= a10 * x0 + a11 * x1 + a12 * x2;
      d2[c] -= a20 * x0 + a21 * x1 + a22 * x2;
    }
  }
}

/// O3 for many right-hand sides at once: solves K X = Y for the first `m` columns of
/// dd.rhs (overwritten) into dd.sol, rows 3i … 3i+2 being link i's rod vector, with the
/// factor of factorMass in data — the sweeps of detail::solveRodSystem (Aᵀ, elimination
/// leaves to root, substitution root to leaves, rod accelerations), each 3 × 3 block applied
/// to whole rows so that the work vectorizes over the columns.
template <typename Scalar, int N>
void solveRodSystemColumns(const ModelTpl<Scalar, N>& model, const DataTpl<Scalar, N>& data,
                           DerivativeDataTpl<Scalar, N>& dd, int m) {
  using Matrix3 = Eigen::Matrix<Scalar, 3, 3>;
  const int n = model.nlinks();
  auto& X = dd.rhs;
  auto& V = dd.sol;
  // dst (rows 3d…) −= A · src (rows 3s…); `assign`: dst = A · src (different rows).
  auto apply = [m](const Matrix3& A, const auto& src, int s, auto& dst, int d, bool assign) {
    applyRows3(A, &src(3 * s, 0), &src(3 * s + 1, 0), &src(3 * s + 2, 0), &dst(3 * d, 0), &dst(3 * d + 1, 0),
               &dst(3 * d + 2, 0), m, assign);
  };
  for (int i = 0; i < n; ++i) {
    const int p = model.parent(i);
    if (p != kBase) X.middleRows(3 * p, 3).leftCols(m) -= X.middleRows(3 * i, 3).leftCols(m);
  }
  for (int i = n - 1; i >= 0; --i) {
    const int p = model.parent(i);
    if (p == kBase) continue;
    const Matrix3 Lm = data.fd_coupling.template block<3, 3>(0, 3 * i) * data.fd_pivot_inv.template block<3, 3>(0, 3 * i);
    dd.elimination.template block<3, 3>(0, 3 * i) = Lm;
    apply(Lm, X, i, X, p, false);
  }
  for (int i = 0; i < n; ++i) {
    const int p = model.parent(i);
    if (p != kBase) apply(Matrix3(data.fd_coupling.template block<3, 3>(0, 3 * i)), V, p, X, i, false);
    apply(Matrix3(data.fd_pivot_inv.template block<3, 3>(0, 3 * i)), X, i, V, i, true);
  }
  for (int i = n - 1; i >= 0; --i) {
    const int p = model.parent(i);
    if (p != kBase) V.middleRows(3 * i, 3).leftCols(m) -= V.middleRows(3 * p, 3).leftCols(m);
  }
}

/// out(:, col0 + c) = sign · B⁻¹ (dd.sol rows) for c < m: per link, J_i⁻¹ (J3) of the rod
/// vector rows, into the rows (φ_i, ψ_i, l_i) of out.
template <typename Scalar, int N, typename Out>
void rodRowsToCoordinates(const ModelTpl<Scalar, N>& model, const DataTpl<Scalar, N>& data,
                          const DerivativeDataTpl<Scalar, N>& dd, int col0, int m, Scalar sign, Out& out) {
  static_assert(Out::IsRowMajor, "rodRowsToCoordinates writes whole rows");
  const auto& V = dd.sol;
  for (int i = 0; i < model.nlinks(); ++i) {
    const Scalar& l = data.length[i];
    Eigen::Matrix<Scalar, 3, 3> T;  // sign · J_i⁻¹ = sign · diag(1/(l cos ψ), 1/l, 1) [e_φ e_ψ u]ᵀ (J3)
    T.row(0) = (sign / (l * data.cos_psi[i])) * data.e_phi.col(i).transpose();
    T.row(1) = (sign / l) * data.e_psi.col(i).transpose();
    T.row(2) = sign * data.u.col(i).transpose();
    applyRows3(T, &V(3 * i, col0), &V(3 * i + 1, col0), &V(3 * i + 2, col0), &out(model.idxPhi(i), 0),
               &out(model.idxPsi(i), 0), &out(model.idxLength(i), 0), m, true);
  }
}

/// Q's μ-sums at the accelerations of data.rod_acceleration: F_i = Σ_j μ_ij a_j into
/// data.mu_sum and the ancestor sums p̈_i = Σ_{a ∈ anc(i)} a_a into data.prefix (N1).
template <typename Scalar, int N>
void muSumsOfAccelerations(const ModelTpl<Scalar, N>& model, DataTpl<Scalar, N>& data) {
  detail::muWeightedSum(model, data, data.rod_acceleration);
}

/// The forward dynamics at (q, q̇, Q) by forwardDynamicsRecursive, with its rod accelerations
/// in data.rod_acceleration and their μ-sums in data.mu_sum. False if M is singular.
template <typename Scalar, int N, typename ConfigVector, typename TangentVector, typename ForceVector>
bool forwardDynamicsWithSums(const ModelTpl<Scalar, N>& model, DataTpl<Scalar, N>& data,
                             const Eigen::MatrixBase<ConfigVector>& q, const Eigen::MatrixBase<TangentVector>& qd,
                             const Eigen::MatrixBase<ForceVector>& Q) {
  forwardDynamicsRecursive(model, data, q, qd, Q);
  if (data.mass_factor_info != Eigen::Success) return false;
  data.rod_acceleration = data.fd_sol;  // O3's a_i = J_i q̈_i + α_i
  muSumsOfAccelerations(model, data);
  return true;
}

/// The regressor Y (3n × 7n) at the frames, rates and accelerations given and the rod
/// accelerations / ancestor sums in data (D6, docs/model.md §14): for link k, with
/// p̈_k = Σ_{a ∈ anc(k)} a_a the acceleration of its proximal joint,
///   Y(·, m_k)      = Σ_{i ∈ anc(k)} e_i J_iᵀ (p̈_k − g)
///   Y(·, m_k n_k)  = Σ_{i ∈ anc(k)} e_i J_iᵀ a_k + e_k J_kᵀ (p̈_k − g)
///   Y(·, m_k n_k²) = e_k J_kᵀ a_k,   Y(·, I_k) = e_k (D4's w),
///   Y(l_k, k_k) = l_k,  Y(l_k, k_k l0_k) = −1,  Y(l_k, c_k) = l̇_k.
template <typename Scalar, int N, typename TangentVector, typename AccelerationVector>
void regressorFromSums(const ModelTpl<Scalar, N>& model, const DataTpl<Scalar, N>& data,
                       DerivativeDataTpl<Scalar, N>& dd, const Eigen::MatrixBase<TangentVector>& qd,
                       const Eigen::MatrixBase<AccelerationVector>& qdd) {
  using Vector3 = Eigen::Matrix<Scalar, 3, 1>;
  auto& Y = dd.regressor;
  Y.setZero();
  const Vector3 g = model.gravity();
  auto addJt = [&](int i, int col, const Vector3& F) {  // J2 into column col, rows of link i
    Y(model.idxPhi(i), col) += data.length[i] * data.cos_psi[i] * data.e_phi.col(i).dot(F);
    Y(model.idxPsi(i), col) += data.length[i] * data.e_psi.col(i).dot(F);
    Y(model.idxLength(i), col) += data.u.col(i).dot(F);
  };
  for (int k = 0; k < model.nlinks(); ++k) {
    const int cm = inertialParameterIndex(model, k, rules::kPiMass);
    const int ch = inertialParameterIndex(model, k, rules::kPiFirstMoment);
    const int cj = inertialParameterIndex(model, k, rules::kPiSecondMoment);
    const Vector3 pg = data.prefix.col(k) - g;
    const Vector3 ak = data.rod_acceleration.col(k);
    for (int i = model.parent(k); i != kBase; i = model.parent(i)) {
      addJt(i, cm, pg);
      addJt(i, ch, ak);
    }
    addJt(k, ch, pg);
    addJt(k, cj, ak);
    const int f = model.idxPhi(k), p = model.idxPsi(k), r = model.idxLength(k);
    const rules::RotaryPartials<Scalar> rot =
        rules::rotaryPartials(model.link(k).inertia, data.cos_psi[k], data.sin_psi[k], Scalar(qd[f]),
                              Scalar(qd[p]), Scalar(qdd[f]), Scalar(qdd[p]));  // D4
    const int ci = inertialParameterIndex(model, k, rules::kPiInertia);
    Y(f, ci) = rot.per_inertia.phi;
    Y(p, ci) = rot.per_inertia.psi;
    Y(r, inertialParameterIndex(model, k, rules::kPiStiffness)) = data.length[k];
    Y(r, inertialParameterIndex(model, k, rules::kPiSpringOffset)) = Scalar(-1);
    Y(r, inertialParameterIndex(model, k, rules::kPiDamping)) = Scalar(qd[r]);
  }
}

/// One column of ∂Q/∂p, parameter `p` of link k: Y ∂π_k/∂p (D6) from dd.regressor into col
/// (3n): parameterColumnsFromRegressor's column alone (the sensitivities of a run take only
/// the columns they need, sim/sensitivity.hpp).
template <typename Scalar, int N, typename Column>
void parameterColumnFromRegressor(const ModelTpl<Scalar, N>& model, const DerivativeDataTpl<Scalar, N>& dd, int k,
                                  rules::LinkParameter p, Column&& col) {
  const auto& L = model.link(k);
  const rules::InertialParameterJacobian<Scalar> Jp =
      rules::inertialParameterJacobian(L.mass, L.com_ratio, L.rest_length, L.stiffness);
  col.setZero();
  for (int t = 0; t < rules::kInertialParameters; ++t)
    if (Jp.d[p][t] != Scalar(0))
      col += Jp.d[p][t] * dd.regressor.col(inertialParameterIndex(model, k, static_cast<rules::InertialParameter>(t)));
}

/// dd.dtau_dp = Y ∂π/∂p (D6), link by link.
template <typename Scalar, int N>
void parameterColumnsFromRegressor(const ModelTpl<Scalar, N>& model, DerivativeDataTpl<Scalar, N>& dd) {
  for (int k = 0; k < model.nlinks(); ++k) {
    const auto& L = model.link(k);
    const rules::InertialParameterJacobian<Scalar> Jp =
        rules::inertialParameterJacobian(L.mass, L.com_ratio, L.rest_length, L.stiffness);
    for (int p = 0; p < rules::kLinkParameters; ++p) {
      auto col = dd.dtau_dp.col(parameterIndex(model, k, static_cast<rules::LinkParameter>(p)));
      col.setZero();
      for (int t = 0; t < rules::kInertialParameters; ++t)
        if (Jp.d[p][t] != Scalar(0))
          col += Jp.d[p][t] * dd.regressor.col(inertialParameterIndex(model, k, static_cast<rules::InertialParameter>(t)));
    }
  }
}

}  // namespace detail

/// ∂Q/∂q and ∂Q/∂q̇ of the inverse dynamics Q = M(q) q̈ + h(q, q̇) (inverseDynamics, N2) into
/// ddata.dtau_dq, ddata.dtau_dv, and ∂Q/∂q̈ = M into data.M (massMatrixFromFrames, M1–M9);
/// data.tau holds Q. Gravity (G1), springs and dampers (S1, S2) included. Block (i, j):
///   ∂Q_i/∂q_j = μ_ij J_iᵀ ∂a_j/∂q_j + δ_ij D_j,   ∂Q_i/∂q̇_j = μ_ij J_iᵀ ∂a_j/∂q̇_j + δ_ij E_j
/// (D1–D5), zero across branches: O(n · depth). Allocation-free.
template <typename Scalar, int N, typename ConfigVector, typename TangentVector, typename AccelerationVector>
void computeInverseDynamicsDerivatives(const ModelTpl<Scalar, N>& model, DataTpl<Scalar, N>& data,
                                       DerivativeDataTpl<Scalar, N>& ddata,
                                       const Eigen::MatrixBase<ConfigVector>& q,
                                       const Eigen::MatrixBase<TangentVector>& qd,
                                       const Eigen::MatrixBase<AccelerationVector>& qdd) {
  using Matrix3 = Eigen::Matrix<Scalar, 3, 3>;
  EXODYN_ASSERT(ddata.fits(model), "exodyn: DerivativeData was made for another model");
  inverseDynamics(model, data, q, qd, qdd);  // frames, a_j in data.rod_acceleration, F in data.mu_sum
  massMatrixFromFrames(model, data);
  detail::linkPartials(model, data, ddata, qd, qdd);
  ddata.dtau_dq.setZero();
  ddata.dtau_dv.setZero();
  auto put = [&](int i, int j, const Scalar& mu) {  // block (i, j) += μ J_iᵀ ∂a_j
    const Matrix3 Jt = ddata.jacobian.template block<3, 3>(0, 3 * i).transpose();
    const Matrix3 bq = mu * (Jt * ddata.acc_dq.template block<3, 3>(0, 3 * j));
    const Matrix3 bv = mu * (Jt * ddata.acc_dv.template block<3, 3>(0, 3 * j));
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b) {
        const int r = detail::coordinateIndex(model, i, a), c = detail::coordinateIndex(model, j, b);
        ddata.dtau_dq(r, c) += bq(a, b);
        ddata.dtau_dv(r, c) += bv(a, b);
      }
  };
  for (int j = 0; j < model.nlinks(); ++j) {
    put(j, j, model.muDiag(j));  // M1
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b) {
        const int r = detail::coordinateIndex(model, j, a), c = detail::coordinateIndex(model, j, b);
        ddata.dtau_dq(r, c) += ddata.own_dq(a, 3 * j + b);
        ddata.dtau_dv(r, c) += ddata.own_dv(a, 3 * j + b);
      }
    for (int i = model.parent(j); i != kBase; i = model.parent(i)) {  // μ_ij = γ_j (M2)
      put(i, j, model.gamma(j));
      put(j, i, model.gamma(j));
    }
  }
}

/// ∂q̈/∂q and ∂q̈/∂q̇ of the forward dynamics q̈ = M⁻¹ (Q − h) into ddata.ddq_dq, ddata.ddq_dv,
/// and M⁻¹ = ∂q̈/∂Q into ddata.Minv when `with_inverse_mass`; data.qdd holds q̈. By
/// ∂q̈/∂x = −M⁻¹ ∂Q/∂x at q̈, with M⁻¹ applied through the O(n) factor (docs/model.md §14):
///   ∂q̈/∂q = −B⁻¹ [A + K⁻¹ (B⁻ᵀ D − P A)],  ∂q̈/∂q̇ = −B⁻¹ [V + K⁻¹ (B⁻ᵀ E − P V)],
///   M⁻¹ = B⁻¹ K⁻¹ B⁻ᵀ,
/// all columns in one batched solve (O(n) per column, O(n²) in all). Returns
/// data.mass_factor_info; on a singular M every output is NaN. Allocation-free.
template <typename Scalar, int N, typename ConfigVector, typename TangentVector, typename ForceVector>
Eigen::ComputationInfo computeForwardDynamicsDerivatives(const ModelTpl<Scalar, N>& model, DataTpl<Scalar, N>& data,
                                                         DerivativeDataTpl<Scalar, N>& ddata,
                                                         const Eigen::MatrixBase<ConfigVector>& q,
                                                         const Eigen::MatrixBase<TangentVector>& qd,
                                                         const Eigen::MatrixBase<ForceVector>& Q,
                                                         bool with_inverse_mass = false) {
  using Matrix3 = Eigen::Matrix<Scalar, 3, 3>;
  EXODYN_ASSERT(ddata.fits(model), "exodyn: DerivativeData was made for another model");
  const int n = model.nlinks(), nq = model.nq();
  if (!detail::forwardDynamicsWithSums(model, data, q, qd, Q)) {
    const Scalar nan = std::numeric_limits<Scalar>::quiet_NaN();
    ddata.ddq_dq.setConstant(nan);
    ddata.ddq_dv.setConstant(nan);
    if (with_inverse_mass) ddata.Minv.setConstant(nan);
    return data.mass_factor_info;
  }
  detail::linkPartials(model, data, ddata, qd, data.qdd);
  const int m = with_inverse_mass ? 3 * nq : 2 * nq;
  ddata.rhs.leftCols(m).setZero();
  // Right-hand sides, block-diagonal: column (j, b) has link j's rows only.
  for (int j = 0; j < n; ++j) {
    const Scalar &l = data.length[j], &c = data.cos_psi[j];
    const Scalar beta = detail::rotaryRodCoefficient(model, data, j);  // P_j = β (I − u uᵀ) (O1)
    const auto u = data.u.col(j);
    Matrix3 Jit;  // J_j⁻ᵀ (J4), columns e_φ/(l c), e_ψ/l, u
    Jit.col(0) = data.e_phi.col(j) / (l * c);
    Jit.col(1) = data.e_psi.col(j) / l;
    Jit.col(2) = u;
    const Matrix3 Aq = ddata.acc_dq.template block<3, 3>(0, 3 * j);
    const Matrix3 Av = ddata.acc_dv.template block<3, 3>(0, 3 * j);
    const Matrix3 Yq = Jit * ddata.own_dq.template block<3, 3>(0, 3 * j) - beta * (Aq - u * (u.transpose() * Aq));
    const Matrix3 Yv = Jit * ddata.own_dv.template block<3, 3>(0, 3 * j) - beta * (Av - u * (u.transpose() * Av));
    for (int b = 0; b < 3; ++b) {
      const int col = detail::coordinateIndex(model, j, b);
      for (int r = 0; r < 3; ++r) {
        ddata.rhs(3 * j + r, col) = Yq(r, b);
        ddata.rhs(3 * j + r, nq + col) = Yv(r, b);
        if (with_inverse_mass) ddata.rhs(3 * j + r, 2 * nq + col) = Jit(r, b);
      }
    }
  }
  detail::solveRodSystemColumns(model, data, ddata, m);
  // + A and + V on the diagonal blocks, then −B⁻¹ (J3).
  for (int j = 0; j < n; ++j)
    for (int b = 0; b < 3; ++b) {
      const int col = detail::coordinateIndex(model, j, b);
      for (int r = 0; r < 3; ++r) {
        ddata.sol(3 * j + r, col) += ddata.acc_dq(r, 3 * j + b);
        ddata.sol(3 * j + r, nq + col) += ddata.acc_dv(r, 3 * j + b);
      }
    }
  detail::rodRowsToCoordinates(model, data, ddata, 0, nq, Scalar(-1), ddata.ddq_dq);
  detail::rodRowsToCoordinates(model, data, ddata, nq, nq, Scalar(-1), ddata.ddq_dv);
  if (with_inverse_mass) detail::rodRowsToCoordinates(model, data, ddata, 2 * nq, nq, Scalar(1), ddata.Minv);
  return data.mass_factor_info;
}

/// The regressor Y(q, q̇, q̈) (3n × 7n) into ddata.regressor, with Q = Y π for π =
/// inertialParameters(model) (D6): Q is linear in the base parameters (m, m n, m n², I, k,
/// k l0, c) of every link. data.tau holds Q (inverseDynamics). O(n · depth), allocation-free.
template <typename Scalar, int N, typename ConfigVector, typename TangentVector, typename AccelerationVector>
const typename DerivativeDataTpl<Scalar, N>::MatrixQX& computeRegressor(
    const ModelTpl<Scalar, N>& model, DataTpl<Scalar, N>& data, DerivativeDataTpl<Scalar, N>& ddata,
    const Eigen::MatrixBase<ConfigVector>& q, const Eigen::MatrixBase<TangentVector>& qd,
    const Eigen::MatrixBase<AccelerationVector>& qdd) {
  EXODYN_ASSERT(ddata.fits(model), "exodyn: DerivativeData was made for another model");
  inverseDynamics(model, data, q, qd, qdd);  // a_j in data.rod_acceleration, p̈ in data.prefix
  detail::regressorFromSums(model, data, ddata, qd, qdd);
  return ddata.regressor;
}

/// ∂Q/∂p of the inverse dynamics for the parameters of every link (mass, inertia,
/// com_ratio, rest_length, stiffness, damping; column parameterIndex) into ddata.dtau_dp,
/// as Y ∂π/∂p (D6); also leaves the regressor in ddata.regressor. Allocation-free.
template <typename Scalar, int N, typename ConfigVector, typename TangentVector, typename AccelerationVector>
void computeInverseDynamicsParameterDerivatives(const ModelTpl<Scalar, N>& model, DataTpl<Scalar, N>& data,
                                                DerivativeDataTpl<Scalar, N>& ddata,
                                                const Eigen::MatrixBase<ConfigVector>& q,
                                                const Eigen::MatrixBase<TangentVector>& qd,
                                                const Eigen::MatrixBase<AccelerationVector>& qdd) {
  computeRegressor(model, data, ddata, q, qd, qdd);
  detail::parameterColumnsFromRegressor(model, ddata);
}

/// ∂q̈/∂p of the forward dynamics (columns parameterIndex) into ddata.ddq_dp, as
/// −M⁻¹ ∂Q/∂p at q̈ = data.qdd, M⁻¹ = B⁻¹ K⁻¹ B⁻ᵀ through the O(n) factor; ddata.dtau_dp
/// holds ∂Q/∂p at that q̈. Returns data.mass_factor_info (NaN outputs on a singular M).
template <typename Scalar, int N, typename ConfigVector, typename TangentVector, typename ForceVector>
Eigen::ComputationInfo computeForwardDynamicsParameterDerivatives(const ModelTpl<Scalar, N>& model,
                                                                  DataTpl<Scalar, N>& data,
                                                                  DerivativeDataTpl<Scalar, N>& ddata,
                                                                  const Eigen::MatrixBase<ConfigVector>& q,
                                                                  const Eigen::MatrixBase<TangentVector>& qd,
                                                                  const Eigen::MatrixBase<ForceVector>& Q) {
  EXODYN_ASSERT(ddata.fits(model), "exodyn: DerivativeData was made for another model");
  if (!detail::forwardDynamicsWithSums(model, data, q, qd, Q)) {
    ddata.ddq_dp.setConstant(std::numeric_limits<Scalar>::quiet_NaN());
    return data.mass_factor_info;
  }
  detail::regressorFromSums(model, data, ddata, qd, data.qdd);
  detail::parameterColumnsFromRegressor(model, ddata);
  const int n = model.nlinks(), m = rules::kLinkParameters * n;
  for (int i = 0; i < n; ++i)  // B⁻ᵀ ∂Q/∂p, link by link (J4)
    for (int c = 0; c < m; ++c) {
      const Eigen::Matrix<Scalar, 3, 1> z = rodJacobianInverseTransposeTimes(
          data, i, Scalar(ddata.dtau_dp(model.idxPhi(i), c)), Scalar(ddata.dtau_dp(model.idxPsi(i), c)),
          Scalar(ddata.dtau_dp(model.idxLength(i), c)));
      for (int r = 0; r < 3; ++r) ddata.rhs(3 * i + r, c) = z[r];
    }
  detail::solveRodSystemColumns(model, data, ddata, m);
  detail::rodRowsToCoordinates(model, data, ddata, 0, m, Scalar(-1), ddata.ddq_dp);
  return data.mass_factor_info;
}

}  // namespace exodyn
