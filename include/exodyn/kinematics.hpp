// exodyn — kinematics of the rod system (docs/model.md §1, §3).
#pragma once

#include <Eigen/Core>

#include <cmath>

#include "exodyn/data.hpp"
#include "exodyn/model.hpp"

namespace exodyn {

/// Link frames from q (docs/model.md §1):
///   u_i     = (cos ψ cos φ, cos ψ sin φ, sin ψ)        rod direction
///   e_phi_i = (−sin φ, cos φ, 0)                      ∂u/∂φ = cos ψ · e_phi
///   e_psi_i = (−sin ψ cos φ, −sin ψ sin φ, cos ψ)    ∂u/∂ψ = e_psi
/// (u, e_phi, e_psi) is orthonormal.
template <typename Scalar, int N, typename ConfigVector>
void computeFrames(const ModelTpl<Scalar, N>& model, DataTpl<Scalar, N>& data,
                   const Eigen::MatrixBase<ConfigVector>& q) {
  using std::cos;
  using std::sin;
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
    data.u.col(i) << cp * cf, cp * sf, sp;
    data.e_phi.col(i) << -sf, cf, Scalar(0);
    data.e_psi.col(i) << -sp * cf, -sp * sf, cp;
  }
}

/// Positions: joint p_i (p = 0 at a root, else the parent's distal end), distal end
/// d_i = p_i + l_i u_i, COM c_i = p_i + n_i l_i u_i. Calls computeFrames.
template <typename Scalar, int N, typename ConfigVector>
void forwardKinematics(const ModelTpl<Scalar, N>& model, DataTpl<Scalar, N>& data,
                       const Eigen::MatrixBase<ConfigVector>& q) {
  computeFrames(model, data, q);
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

/// Rod velocity v_i = d/dt (l_i u_i) = J_i (φ̇_i, ψ̇_i, l̇_i) with
/// J_i = [l_i cos ψ_i e_phi_i, l_i e_psi_i, u_i] (docs/model.md §3). Needs the frames.
template <typename Scalar, int N, typename TangentVector>
void computeRodVelocities(const ModelTpl<Scalar, N>& model, DataTpl<Scalar, N>& data,
                          const Eigen::MatrixBase<TangentVector>& qd) {
  for (int i = 0; i < model.nlinks(); ++i) {
    const Scalar& l = data.length[i];
    data.rod_velocity.col(i) = (l * data.cos_psi[i] * qd[model.idxPhi(i)]) * data.e_phi.col(i) +
                               (l * qd[model.idxPsi(i)]) * data.e_psi.col(i) +
                               qd[model.idxLength(i)] * data.u.col(i);
  }
}

/// Positions and velocities of joints, distal ends and COMs.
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
/// Column blocks of the link itself and of its ancestors are J_a (docs/model.md §3);
/// all others are zero.
template <typename Scalar, int N, typename JacobianMatrix>
void distalJacobian(const ModelTpl<Scalar, N>& model, const DataTpl<Scalar, N>& data, int link,
                    const Eigen::MatrixBase<JacobianMatrix>& J_) {
  auto& J = const_cast<Eigen::MatrixBase<JacobianMatrix>&>(J_).derived();
  J.setZero();
  for (int a = link; a != kBase; a = model.parent(a)) {
    const Scalar& l = data.length[a];
    J.col(model.idxPhi(a)) = (l * data.cos_psi[a]) * data.e_phi.col(a);
    J.col(model.idxPsi(a)) = l * data.e_psi.col(a);
    J.col(model.idxLength(a)) = data.u.col(a);
  }
}

}  // namespace exodyn
