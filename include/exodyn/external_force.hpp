// exodyn — external point forces (docs/model.md §12, rule X1): a force F (world frame) at a
// material point of a link, a fraction s of its length from its proximal joint (s = 1: the
// distal end), mapped to generalized forces by virtual work, Q = J_pointᵀ F.
//
//   p = Σ_{a ∈ anc(i)} l_a u_a + s l_i u_i,   J_point = [J_a for a ∈ anc(i)] and s J_i,
//
// with J_a the rod Jacobian (rule J1, rod_jacobian.hpp). Everything reads the link frames in
// data (computeFrames first), costs O(depth) and allocates nothing.
#pragma once

#include <Eigen/Core>

#include "exodyn/data.hpp"
#include "exodyn/detail/checks.hpp"
#include "exodyn/kinematics.hpp"
#include "exodyn/model.hpp"
#include "exodyn/rod_jacobian.hpp"

namespace exodyn {

/// The point of link `link` at the fraction s of its length from its proximal joint, in the
/// world (K2: p_i + s l_i u_i).
template <typename Scalar, int N>
Eigen::Matrix<Scalar, 3, 1> pointPosition(const ModelTpl<Scalar, N>& model, const DataTpl<Scalar, N>& data,
                                          int link, const Scalar& s) {
  Eigen::Matrix<Scalar, 3, 1> p = (s * data.length[link]) * data.u.col(link);
  for (int a = model.parent(link); a != kBase; a = model.parent(a)) p += data.length[a] * data.u.col(a);
  return p;
}

/// The point's velocity J_point q̇ (J1 of the link scaled by s, plus its ancestors').
template <typename Scalar, int N, typename TangentVector>
Eigen::Matrix<Scalar, 3, 1> pointVelocity(const ModelTpl<Scalar, N>& model, const DataTpl<Scalar, N>& data,
                                          int link, const Scalar& s, const Eigen::MatrixBase<TangentVector>& qd) {
  detail::checkVector(model, qd);
  Eigen::Matrix<Scalar, 3, 1> v = s * rodJacobianTimes(model, data, link, qd);
  for (int a = model.parent(link); a != kBase; a = model.parent(a)) v += rodJacobianTimes(model, data, a, qd);
  return v;
}

/// The point's Jacobian J_point (3 × 3n) into the caller's J: distalJacobian with the link's
/// own block scaled by s.
template <typename Scalar, int N, typename JacobianMatrix>
void pointJacobian(const ModelTpl<Scalar, N>& model, const DataTpl<Scalar, N>& data, int link, const Scalar& s,
                   const Eigen::MatrixBase<JacobianMatrix>& J_) {
  auto& J = const_cast<Eigen::MatrixBase<JacobianMatrix>&>(J_).derived();
  distalJacobian(model, data, link, J);
  J.col(model.idxPhi(link)) *= s;
  J.col(model.idxPsi(link)) *= s;
  J.col(model.idxLength(link)) *= s;
}

/// X1: Q += J_pointᵀ F for a force F (world) at the fraction s of link `link` (3n, added to
/// what Q holds, so several forces accumulate): J_aᵀ F (J2) at every ancestor a, s J_iᵀ F at
/// the link itself.
template <typename Scalar, int N, typename Vec3, typename OutVector>
void addPointForce(const ModelTpl<Scalar, N>& model, const DataTpl<Scalar, N>& data, int link, const Scalar& s,
                   const Eigen::MatrixBase<Vec3>& F, const Eigen::MatrixBase<OutVector>& Q_) {
  auto& Q = const_cast<Eigen::MatrixBase<OutVector>&>(Q_).derived();
  detail::checkVector(model, Q);
  Eigen::Matrix<Scalar, 3, 3> Ja;
  for (int a = link; a != kBase; a = model.parent(a)) {
    rodJacobian(data, a, Ja);  // J1
    const Eigen::Matrix<Scalar, 3, 1> b = Ja.transpose() * F;  // J2
    const Scalar w = a == link ? s : Scalar(1);
    Q[model.idxPhi(a)] += w * b[0];
    Q[model.idxPsi(a)] += w * b[1];
    Q[model.idxLength(a)] += w * b[2];
  }
}

/// The force's power F · v_point (equals Qᵀ q̇ with Q from addPointForce).
template <typename Scalar, int N, typename Vec3, typename TangentVector>
Scalar pointForcePower(const ModelTpl<Scalar, N>& model, const DataTpl<Scalar, N>& data, int link, const Scalar& s,
                       const Eigen::MatrixBase<Vec3>& F, const Eigen::MatrixBase<TangentVector>& qd) {
  return F.dot(pointVelocity(model, data, link, s, qd));
}

}  // namespace exodyn
