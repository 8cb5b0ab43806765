// exodyn — the rules of a link's joint (docs/model.md §12): B1 (the body frame carried
// through a Cardan joint), A1 (the joint angles and their gradients), A2 (their rates, per
// link) and T1 (one step of the joint-motor generalized forces).
//
// Like the other element rules (rules/frame.hpp) these are plain functions of scalars and
// 3-vectors (std::array), generic in the scalar type; joints.hpp calls them link by link.
//
// A joint has three constant unit vectors, mutually orthogonal: a1 (fixed in the parent's
// body frame), a2 (fixed in the link's body frame) and d (the link's rod direction in its
// own body frame). At zero angles the two frames coincide, so all three are given in one
// basis. With b1 = a1 × d and b2 = a2 × d, {d, b1, b2} is an orthonormal basis and
//
//   R(θ1 about a1) R(θ2 about a2) d = cos θ2 (cos θ1 d + sin θ1 b1) + sin θ2 b2.
#pragma once

#include <array>
#include <cmath>

#include "exodyn/rules/frame.hpp"

namespace exodyn {
namespace rules {

template <typename S>
Vec3<S> cross(const Vec3<S>& a, const Vec3<S>& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}

/// A 3 × 3 matrix as its three columns.
template <typename S>
using Mat3 = std::array<Vec3<S>, 3>;

/// B1: the rotation by the angle of cosine c and sine s about the unit axis a (Rodrigues),
/// R = c I + s [a]× + (1 − c) a aᵀ, as its columns.
template <typename S>
Mat3<S> axisRotation(const Vec3<S>& a, const S& c, const S& s) {
  const S t = S(1) - c;
  return {{{c + t * a[0] * a[0], t * a[1] * a[0] + s * a[2], t * a[2] * a[0] - s * a[1]},
           {t * a[0] * a[1] - s * a[2], c + t * a[1] * a[1], t * a[2] * a[1] + s * a[0]},
           {t * a[0] * a[2] + s * a[1], t * a[1] * a[2] - s * a[0], c + t * a[2] * a[2]}}};
}

/// The angles of one joint and their gradients on the unit sphere.
template <typename S>
struct JointAngles {
  S theta1, theta2;
  /// ∂θ_k/∂v along the sphere (tangent to it at v), in the parent's frame: for a rate or a
  /// virtual displacement v̇ ⊥ v, θ̇_k = grad_k · v̇ (rule A2).
  Vec3<S> grad1, grad2;
};

/// A1: the angles (θ1, θ2) with R(θ1 about a1) R(θ2 about a2) d = v, for the link's rod
/// direction v = R_parentᵀ u in its parent's body frame (a unit vector):
///
///   x = v·d, y = v·b1, z = v·b2 (b1 = a1 × d, b2 = a2 × d);
///   θ1 = atan2(y, x) ∈ (−π, π],  θ2 = atan2(z, √(x² + y²)) ∈ [−π/2, π/2]  (cos θ2 ≥ 0);
///   grad θ1 = (x b1 − y d) / (x² + y²),  grad θ2 = (b2 − z v) / √(x² + y²).
///
/// Singular (gimbal lock) where cos θ2 = √(x² + y²) = 0, i.e. v = ±a1: there θ1 is
/// undefined (atan2(0, 0) = 0 is returned) and the gradients are infinite.
template <typename S>
JointAngles<S> cardanAngles(const Vec3<S>& v, const Vec3<S>& a1, const Vec3<S>& a2, const Vec3<S>& d) {
  using std::atan2;
  using std::sqrt;
  const Vec3<S> b1 = cross(a1, d), b2 = cross(a2, d);
  const S x = dot(v, d), y = dot(v, b1), z = dot(v, b2);
  const S cc = x * x + y * y;
  const S c = sqrt(cc);
  JointAngles<S> r;
  r.theta1 = atan2(y, x);
  r.theta2 = atan2(z, c);
  for (int k = 0; k < 3; ++k) {
    r.grad1[k] = (x * b1[k] - y * d[k]) / cc;
    r.grad2[k] = (b2[k] - z * v[k]) / c;
  }
  return r;
}

/// A2 (per link): the joint rates θ̇_k = g_k · (u̇ − ω_p × u) and the link's body angular
/// velocity ω = ω_p + θ̇1 a1 + θ̇2 a2, all vectors in the world: g_k the gradients of A1 and
/// a1, a2 the joint's axes carried into the world (R_p a1, R a2), ω_p the parent's angular
/// velocity (0 for the base), u̇ = cos ψ φ̇ e_φ + ψ̇ e_ψ the rod direction's rate (K1).
template <typename S>
struct JointRates {
  S theta1_dot, theta2_dot;
  Vec3<S> omega;
};

template <typename S>
JointRates<S> jointRates(const Vec3<S>& g1, const Vec3<S>& g2, const Vec3<S>& a1, const Vec3<S>& a2,
                         const Vec3<S>& omega_parent, const Vec3<S>& u, const Vec3<S>& u_dot) {
  const Vec3<S> wxu = cross(omega_parent, u);
  const Vec3<S> rel = {u_dot[0] - wxu[0], u_dot[1] - wxu[1], u_dot[2] - wxu[2]};
  JointRates<S> r;
  r.theta1_dot = dot(g1, rel);
  r.theta2_dot = dot(g2, rel);
  for (int k = 0; k < 3; ++k) r.omega[k] = omega_parent[k] + r.theta1_dot * a1[k] + r.theta2_dot * a2[k];
  return r;
}

/// T1, one link, visited children first (decreasing index). The virtual work of the motor
/// torques, δW = Σ_c τ_c · δθ_c, with δθ_c = G_c (δu_c + u_c × δΩ_p) (A2) and the body
/// rotations δΩ_c = δΩ_p + a1 δθ1_c + a2 δθ2_c (δΩ = 0 at the base), collected backwards:
///
///   τ̂ = (τ1 + a1·λ, τ2 + a2·λ),  μ = τ̂1 g1 + τ̂2 g2,
///   Q(φ) = cos ψ e_φ·μ,  Q(ψ) = e_ψ·μ,  Q(l) = 0,  λ_parent += λ + μ × u,
///
/// where λ is what the link's children passed on (the coefficient of δΩ of this link in δW)
/// and a1, a2, g1, g2 are the world vectors of A2.
template <typename S>
struct MotorStep {
  S q_phi, q_psi;
  Vec3<S> to_parent;  ///< add to the parent's λ (drop at the base)
};

template <typename S>
MotorStep<S> motorStep(const S& tau1, const S& tau2, const Vec3<S>& lambda, const Vec3<S>& a1,
                       const Vec3<S>& a2, const Vec3<S>& g1, const Vec3<S>& g2, const Vec3<S>& u,
                       const Vec3<S>& e_phi, const Vec3<S>& e_psi, const S& cos_psi) {
  const S t1 = tau1 + dot(a1, lambda), t2 = tau2 + dot(a2, lambda);
  const Vec3<S> mu = {t1 * g1[0] + t2 * g2[0], t1 * g1[1] + t2 * g2[1], t1 * g1[2] + t2 * g2[2]};
  const Vec3<S> mxu = cross(mu, u);
  MotorStep<S> r;
  r.q_phi = cos_psi * dot(e_phi, mu);
  r.q_psi = dot(e_psi, mu);
  r.to_parent = {lambda[0] + mxu[0], lambda[1] + mxu[1], lambda[2] + mxu[2]};
  return r;
}

}  // namespace rules
}  // namespace exodyn
