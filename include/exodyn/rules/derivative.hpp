// exodyn — rules D1–D6: the partial derivatives of the element rules, and the inertial
// parameters in which Q is linear (docs/model.md §14). Generic in the scalar, like every
// rule (frame.hpp): plain values in, small structs out.
//
// With absolute coordinates every per-link quantity — the frame (K1), the Jacobian J_i (J1),
// α_i (C1), the rod acceleration a_i = J_i q̈_i + α_i, the rotary terms (M3, C2), gravity (G1),
// spring and damper (S1, S2) — depends on the coordinates of link i alone, and the mass
// coefficients μ_ij (M1, M2) on the parameters alone. So these rules are per link; the
// algorithms (derivatives.hpp) couple the links only through μ.
#pragma once

#include "exodyn/rules/frame.hpp"
#include "exodyn/rules/mass.hpp"
#include "exodyn/rules/velocity.hpp"

namespace exodyn {
namespace rules {

/// D1, the frame's own turn: for v = v_φ e_φ + v_ψ e_ψ + v_u u (K1) whose components do not
/// depend on φ, by ∂e_φ/∂φ = −cos ψ u + sin ψ e_ψ, ∂e_ψ/∂φ = −sin ψ e_φ, ∂u/∂φ = cos ψ e_φ:
///   ∂v/∂φ = (cos ψ v_u − sin ψ v_ψ) e_φ + sin ψ v_φ e_ψ − cos ψ v_φ u.
template <typename S>
FrameComponents<S> frameTurnPhi(const FrameComponents<S>& v, const S& cos_psi, const S& sin_psi) {
  return {cos_psi * v.u - sin_psi * v.psi, sin_psi * v.phi, -(cos_psi * v.phi)};
}

/// D1, the ψ part: ∂e_φ/∂ψ = 0, ∂e_ψ/∂ψ = −u, ∂u/∂ψ = e_ψ, so the frame's turn adds
///   (0, v_u, −v_ψ) to the partials of the components.
template <typename S>
FrameComponents<S> frameTurnPsi(const FrameComponents<S>& v) {
  return {S(0), v.u, -v.psi};
}

/// D2: the derivative of J2 at a fixed force F, ∂(J_iᵀ F)/∂(φ_i, ψ_i, l_i) — the Hessian of
/// F·(l_i u_i), hence symmetric — from the components f = (e_φ·F, e_ψ·F, u·F) of F in the
/// link's frame (D1 applied to the columns l cos ψ e_φ, l e_ψ, u of J_i):
///   row φ: ( l c (s f_ψ − c f_u),  −l s f_φ,  c f_φ )
///   row ψ: ( −l s f_φ,             −l f_u,     f_ψ  )
///   row l: ( c f_φ,                f_ψ,        0    )
template <typename S>
Block3<S> jacobianTransposePartials(const S& l, const S& cos_psi, const S& sin_psi, const FrameComponents<S>& f) {
  const S &c = cos_psi, &s = sin_psi;
  const S a = -(l * s * f.phi), b = c * f.phi;
  return {{{l * c * (s * f.psi - c * f.u), a, b}, {a, -(l * f.u), f.psi}, {b, f.psi, S(0)}}};
}

/// D3: the rod acceleration a = J q̈ + α (J1, C1) of one link in its frame, and the partials
/// of its components (the frame held fixed; D1 adds the frame's turn):
///   a_φ = l c φ̈ + 2 c l̇ φ̇ − 2 l s φ̇ ψ̇,  a_ψ = l ψ̈ + 2 l̇ ψ̇ + l s c φ̇²,  a_u = l̈ − l (c² φ̇² + ψ̇²);
///   ∂/∂ψ: (−l s φ̈ − 2 s l̇ φ̇ − 2 l c φ̇ψ̇,  l (c² − s²) φ̇²,  2 l c s φ̇²)
///   ∂/∂l: (c φ̈ − 2 s φ̇ψ̇,  ψ̈ + s c φ̇²,  −(c² φ̇² + ψ̇²))
///   ∂/∂φ̇: (2 c l̇ − 2 l s ψ̇,  2 l s c φ̇,  −2 l c² φ̇);  ∂/∂ψ̇: (−2 l s φ̇,  2 l̇,  −2 l ψ̇);
///   ∂/∂l̇: (2 c φ̇,  2 ψ̇,  0);  ∂/∂q̈: the columns of J, (l c, 0, 0), (0, l, 0), (0, 0, 1).
template <typename S>
struct RodAccelerationPartials {
  FrameComponents<S> a;          ///< a = J q̈ + α
  FrameComponents<S> d_psi, d_l; ///< ∂(a_φ, a_ψ, a_u)/∂ψ and ∂/∂l (∂/∂φ = 0)
  FrameComponents<S> d_rate[3];  ///< ∂a/∂(φ̇, ψ̇, l̇)
};

template <typename S>
RodAccelerationPartials<S> rodAccelerationPartials(const S& l, const S& cos_psi, const S& sin_psi,
                                                   const S& phi_rate, const S& psi_rate, const S& length_rate,
                                                   const S& phi_acc, const S& psi_acc, const S& length_acc) {
  const S &c = cos_psi, &s = sin_psi, &fd = phi_rate, &pd = psi_rate, &ld = length_rate;
  const FrameComponents<S> al = alpha(l, c, s, fd, pd, ld);  // C1
  RodAccelerationPartials<S> r;
  r.a = {l * c * phi_acc + al.phi, l * psi_acc + al.psi, length_acc + al.u};  // J1 q̈ + α
  const S ff = fd * fd, fp = fd * pd, cs = c * s;
  r.d_psi = {-(l * s * phi_acc) - S(2) * s * ld * fd - S(2) * l * c * fp, l * (c * c - s * s) * ff,
             S(2) * l * cs * ff};
  r.d_l = {c * phi_acc - S(2) * s * fp, psi_acc + cs * ff, -(c * c * ff + pd * pd)};
  r.d_rate[0] = {S(2) * c * ld - S(2) * l * s * pd, S(2) * l * cs * fd, -(S(2) * l * c * c * fd)};
  r.d_rate[1] = {-(S(2) * l * s * fd), S(2) * ld, -(S(2) * l * pd)};
  r.d_rate[2] = {S(2) * c * fd, S(2) * pd, S(0)};
  return r;
}

/// D4: the rotary terms of link i per unit inertia (M3's rotary part times q̈ plus C2),
///   w = (c² φ̈ − 2 s c φ̇ψ̇,  ψ̈ + s c φ̇²)   (I_i w are the terms; w is the regressor column of I_i),
/// and the partials of I_i w: ∂/∂ψ = I (−2 s c φ̈ − 2 (c² − s²) φ̇ψ̇,  (c² − s²) φ̇²),
/// ∂/∂φ̇ = I (−2 s c ψ̇, 2 s c φ̇), ∂/∂ψ̇ = I (−2 s c φ̇, 0); none in φ or l, no l row.
template <typename S>
struct RotaryPartials {
  AngleTerms<S> per_inertia;            ///< w
  AngleTerms<S> d_psi, d_phi_rate, d_psi_rate;  ///< partials of I w
};

template <typename S>
RotaryPartials<S> rotaryPartials(const S& inertia, const S& cos_psi, const S& sin_psi, const S& phi_rate,
                                 const S& psi_rate, const S& phi_acc, const S& psi_acc) {
  const S &c = cos_psi, &s = sin_psi, &fd = phi_rate, &pd = psi_rate, &I = inertia;
  const S cs = c * s, c2s2 = c * c - s * s;
  RotaryPartials<S> r;
  r.per_inertia = {c * c * phi_acc - S(2) * cs * fd * pd, psi_acc + cs * fd * fd};
  r.d_psi = {I * (-(S(2) * cs * phi_acc) - S(2) * c2s2 * fd * pd), I * c2s2 * fd * fd};
  r.d_phi_rate = {-(S(2) * I * cs * pd), S(2) * I * cs * fd};
  r.d_psi_rate = {-(S(2) * I * cs * fd), S(0)};
  return r;
}

/// D5: the partials of the axial terms S1 k (l − l0) and S2 c l̇ of a link's l row.
template <typename S>
struct AxialPartials {
  S d_length, d_length_rate;            ///< k and c
  S d_stiffness, d_rest_length, d_damping;  ///< l − l0, −k, l̇
};

template <typename S>
AxialPartials<S> axialPartials(const S& stiffness, const S& damping, const S& l, const S& rest_length,
                               const S& length_rate) {
  return {stiffness, damping, l - rest_length, -stiffness, length_rate};
}

/// D6: the base parameters of link k in which Q is linear,
///   π_k = (m_k, m_k n_k, m_k n_k², I_k, k_k, k_k l0_k, c_k),
/// since Q = Σ_k m_k J_{c_k}ᵀ (c̈_k − g) + rotary (I_k) + S1 + S2 with the COM c_k = p_k + n_k r_k
/// (K2): μ and γ (M1, M2) are sums of m, m n and m n² over the links. kInertialParameters per link.
constexpr int kInertialParameters = 7;
enum InertialParameter { kPiMass = 0, kPiFirstMoment, kPiSecondMoment, kPiInertia, kPiStiffness,
                         kPiSpringOffset, kPiDamping };

/// The physical parameters of a link the derivatives are taken with respect to.
constexpr int kLinkParameters = 6;
enum LinkParameter { kMass = 0, kInertia, kComRatio, kRestLength, kStiffness, kDamping };

template <typename S>
struct InertialParameters {
  S pi[kInertialParameters];
};

template <typename S>
InertialParameters<S> inertialParameters(const S& mass, const S& inertia, const S& com_ratio,
                                         const S& rest_length, const S& stiffness, const S& damping) {
  return {{mass, mass * com_ratio, mass * com_ratio * com_ratio, inertia, stiffness, stiffness * rest_length,
           damping}};
}

/// D6, ∂π_k/∂p_k: d[p][t] = ∂π_t/∂p for p a LinkParameter and t an InertialParameter:
///   ∂/∂m = (1, n, n², 0, 0, 0, 0), ∂/∂I = e_I, ∂/∂n = (0, m, 2 m n, 0, …),
///   ∂/∂l0 = k e_{k l0}, ∂/∂k = e_k + l0 e_{k l0}, ∂/∂c = e_c.
template <typename S>
struct InertialParameterJacobian {
  S d[kLinkParameters][kInertialParameters];
};

template <typename S>
InertialParameterJacobian<S> inertialParameterJacobian(const S& mass, const S& com_ratio, const S& rest_length,
                                                       const S& stiffness) {
  InertialParameterJacobian<S> J;
  for (auto& row : J.d)
    for (S& x : row) x = S(0);
  J.d[kMass][kPiMass] = S(1);
  J.d[kMass][kPiFirstMoment] = com_ratio;
  J.d[kMass][kPiSecondMoment] = com_ratio * com_ratio;
  J.d[kInertia][kPiInertia] = S(1);
  J.d[kComRatio][kPiFirstMoment] = mass;
  J.d[kComRatio][kPiSecondMoment] = S(2) * mass * com_ratio;
  J.d[kRestLength][kPiSpringOffset] = stiffness;
  J.d[kStiffness][kPiStiffness] = S(1);
  J.d[kStiffness][kPiSpringOffset] = rest_length;
  J.d[kDamping][kPiDamping] = S(1);
  return J;
}

}  // namespace rules
}  // namespace exodyn
