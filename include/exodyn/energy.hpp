// exodyn — kinetic and potential energy, from the kinematics (docs/model.md §1).
//
// Deliberately computed from positions and COM velocities, not from M: the tests use
// these as an independent path (M = ∂²T/∂q̇² by automatic differentiation).
#pragma once

#include <Eigen/Core>

#include "exodyn/data.hpp"
#include "exodyn/kinematics.hpp"
#include "exodyn/model.hpp"

namespace exodyn {

/// T = Σ ½ m_i |ċ_i|² + ½ I_i (ψ̇_i² + cos²ψ_i φ̇_i²).
template <typename Scalar, int N, typename ConfigVector, typename TangentVector>
Scalar kineticEnergy(const ModelTpl<Scalar, N>& model, DataTpl<Scalar, N>& data,
                     const Eigen::MatrixBase<ConfigVector>& q,
                     const Eigen::MatrixBase<TangentVector>& qd) {
  forwardKinematics(model, data, q, qd);
  Scalar T(0);
  for (int i = 0; i < model.nlinks(); ++i) {
    const auto& L = model.link(i);
    const Scalar& fd = qd[model.idxPhi(i)];
    const Scalar& pd = qd[model.idxPsi(i)];
    const Scalar& c = data.cos_psi[i];
    T += Scalar(0.5) * L.mass * data.com_velocity.col(i).squaredNorm() +
         Scalar(0.5) * L.inertia * (pd * pd + c * c * fd * fd);
  }
  return T;
}

/// V = Σ −m_i g·c_i + ½ k_i (l_i − l0_i)².
template <typename Scalar, int N, typename ConfigVector>
Scalar potentialEnergy(const ModelTpl<Scalar, N>& model, DataTpl<Scalar, N>& data,
                       const Eigen::MatrixBase<ConfigVector>& q) {
  forwardKinematics(model, data, q);
  Scalar V(0);
  for (int i = 0; i < model.nlinks(); ++i) {
    const auto& L = model.link(i);
    const Scalar dl = data.length[i] - L.rest_length;
    V += -L.mass * model.gravity().dot(data.com.col(i)) + Scalar(0.5) * L.stiffness * dl * dl;
  }
  return V;
}

}  // namespace exodyn
