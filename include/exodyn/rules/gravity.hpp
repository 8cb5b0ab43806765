// exodyn — rule G1: the gravity term ∂V_g/∂q (docs/model.md §6). Generic in the scalar.
#pragma once

#include "exodyn/rules/frame.hpp"

namespace exodyn {
namespace rules {

/// Terms of one link in its rows (φ_i, ψ_i, l_i).
template <typename S>
struct LinkTerms {
  S phi, psi, length;
};

/// G1: with V_g = −Σ_k m_k g·c_k and γ_i of M2,
///   φ_i: −γ_i l_i cos ψ_i (g·e_φ,i),   ψ_i: −γ_i l_i (g·e_ψ,i),   l_i: −γ_i (g·u_i).
/// For g = (0, 0, −g0): (0, γ_i g0 l_i cos ψ_i, γ_i g0 sin ψ_i), as in the seed's (9)–(10).
template <typename S>
LinkTerms<S> gravityTerms(const S& gamma_i, const S& l, const S& cos_psi, const S& g_dot_e_phi,
                          const S& g_dot_e_psi, const S& g_dot_u) {
  return {-gamma_i * l * cos_psi * g_dot_e_phi, -gamma_i * l * g_dot_e_psi, -gamma_i * g_dot_u};
}

/// G1 with the dot products taken in the link's frame (K1).
template <typename S>
LinkTerms<S> gravityTerms(const S& gamma_i, const S& l, const S& cos_psi, const Vec3<S>& g,
                          const Frame<S>& f) {
  return gravityTerms(gamma_i, l, cos_psi, dot(g, f.e_phi), dot(g, f.e_psi), dot(g, f.u));
}

}  // namespace rules
}  // namespace exodyn
