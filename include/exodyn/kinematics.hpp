// exodyn — kinematics of the rod system (docs/model.md §1, §3): the frames (phase one of
// every algorithm), positions, velocities and the distal Jacobian.
#pragma once

#include <Eigen/Core>

#include <cmath>

#include "exodyn/data.hpp"
#include "exodyn/detail/checks.hpp"
#include "exodyn/model.hpp"
#include "exodyn/rod_jacobian.hpp"
#include "exodyn/rules/frame.hpp"

namespace exodyn {

/// Phase one: the link frames of q (rule K1, docs/model.md §1) into data — cos/sin of φ_i
/// and ψ_i, l_i, and (u, e_φ, e_ψ) per link. Every `…FromFrames` term and the O(n)
/// algorithms read these; call it once per q.
template <typename Scalar, int N, typename ConfigVector>
void computeFrames(const ModelTpl<Scalar, N>& model, DataTpl<Scalar, N>& data,
                   const Eigen::MatrixBase<ConfigVector>& q) {
  using std::cos;
  using std::sin;
  detail::checkData(model, data);
  detail::checkVector(model, q);
  const int n = model.nlinks();
  for (int i = 0; i < n; ++i) {
    const Scalar& phi = q[model.idxPhi(i)];
    const Scalar& psi = q[model.idxPsi(i)];
    const Scalar cf = cos(phi), sf = sin(phi), cp = cos(psi), sp = sin(psi);
    data.cos_phi[i] = cf;
    data.sin_phi[i] = sf;
    data.cos_psi[i] = cp;
    data.sin_psi[i] = sp;
    data.length[i] = q[model.idxLength(i)];
    const rules::Frame<Scalar> F = rules::frame(cf, sf, cp, sp);  // K1
    data.u.col(i) << F.u[0], F.u[1], F.u[2];
    data.e_phi.col(i) << F.e_phi[0], F.e_phi[1], F.e_phi[2];
    data.e_psi.col(i) << F.e_psi[0], F.e_psi[1], F.e_psi[2];
  }
}

namespace detail {
/// cos Δ and sin Δ of Δ = φ_i − φ_j from the frames (angle-difference identities).
template <typename Scalar, int N>
void cosSinDelta(const DataTpl<Scalar, N>& data, int i, int j, Scalar& cd, Scalar& sd) {
  cd = data.cos_phi[i] * data.cos_phi[j] + data.sin_phi[i] * data.sin_phi[j];
  sd = data.sin_phi[i] * data.cos_phi[j] - data.cos_phi[i] * data.sin_phi[j];
}
}  // namespace detail

/// Positions at the frames in data (rule K2): joint p_i (0 at a root, else the parent's
/// distal end), distal end d_i = p_i + l_i u_i, COM c_i = p_i + n_i l_i u_i.
template <typename Scalar, int N>
void positionsFromFrames(const ModelTpl<Scalar, N>& model, DataTpl<Scalar, N>& data) {
  for (int i = 0; i < model.nlinks(); ++i) {
    const int p = model.parent(i);
    if (p == kBase)
      data.joint.col(i).setZero();
    else
      data.joint.col(i) = data.distal.col(p);
    const Scalar& l = data.length[i];
    data.distal.col(i) = data.joint.col(i) + l * data.u.col(i);
    data.com.col(i) = data.joint.col(i) + model.link(i).com_ratio * l * data.u.col(i);
  }
}

/// Positions of joints, distal ends and COMs (rule K2). Calls computeFrames.
template <typename Scalar, int N, typename ConfigVector>
void forwardKinematics(const ModelTpl<Scalar, N>& model, DataTpl<Scalar, N>& data,
                       const Eigen::MatrixBase<ConfigVector>& q) {
  computeFrames(model, data, q);
  positionsFromFrames(model, data);
}

/// Rod velocities ṙ_i = J_i q̇_i (rule J1) into data.rod_velocity. Needs the frames.
template <typename Scalar, int N, typename TangentVector>
void computeRodVelocities(const ModelTpl<Scalar, N>& model, DataTpl<Scalar, N>& data,
                          const Eigen::MatrixBase<TangentVector>& qd) {
  detail::checkVector(model, qd);
  for (int i = 0; i < model.nlinks(); ++i) data.rod_velocity.col(i) = rodJacobianTimes(model, data, i, qd);
}

/// Positions and velocities of joints, distal ends and COMs (rule K2 and its derivative).
template <typename Scalar, int N, typename ConfigVector, typename TangentVector>
void forwardKinematics(const ModelTpl<Scalar, N>& model, DataTpl<Scalar, N>& data,
                       const Eigen::MatrixBase<ConfigVector>& q,
                       const Eigen::MatrixBase<TangentVector>& qd) {
  forwardKinematics(model, data, q);
  computeRodVelocities(model, data, qd);
  for (int i = 0; i < model.nlinks(); ++i) {
    const int p = model.parent(i);
    if (p == kBase)
      data.joint_velocity.col(i).setZero();
    else
      data.joint_velocity.col(i) = data.distal_velocity.col(p);
    data.distal_velocity.col(i) = data.joint_velocity.col(i) + data.rod_velocity.col(i);
    data.com_velocity.col(i) =
        data.joint_velocity.col(i) + model.link(i).com_ratio * data.rod_velocity.col(i);
  }
}

/// Jacobian (3 × 3n) of link `link`'s distal end with respect to q, at the frames
/// last computed in `data` (call computeFrames or forwardKinematics first).
/// Column blocks of the link itself and of its ancestors are J_a (rule J1, docs/model.md §3);
/// all others are zero.
template <typename Scalar, int N, typename JacobianMatrix>
void distalJacobian(const ModelTpl<Scalar, N>& model, const DataTpl<Scalar, N>& data, int link,
                    const Eigen::MatrixBase<JacobianMatrix>& J_) {
  auto& J = const_cast<Eigen::MatrixBase<JacobianMatrix>&>(J_).derived();
  EXODYN_ASSERT(J.rows() == 3 && J.cols() == model.nq(), "exodyn: distalJacobian needs a 3 x 3n matrix");
  J.setZero();
  Eigen::Matrix<Scalar, 3, 3> Ja;
  for (int a = link; a != kBase; a = model.parent(a)) {
    rodJacobian(data, a, Ja);
    J.col(model.idxPhi(a)) = Ja.col(0);
    J.col(model.idxPsi(a)) = Ja.col(1);
    J.col(model.idxLength(a)) = Ja.col(2);
  }
}

}  // namespace exodyn
