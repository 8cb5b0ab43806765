// exodyn — rules C1, C2 and V1–V15: the velocity-product terms of h(q, q̇) (docs/model.md §4).
// Generic in the scalar (frame.hpp).
#pragma once

namespace exodyn {
namespace rules {

/// α in the link's frame: α = phi e_φ + psi e_ψ + u u.
template <typename S>
struct FrameComponents {
  S phi, psi, u;
};

/// C1: α_i, the part of d²/dt² (l_i u_i) that is quadratic in the rates:
///   α = (2 cos ψ l̇ φ̇ − 2 l sin ψ φ̇ ψ̇) e_φ + (2 l̇ ψ̇ + l sin ψ cos ψ φ̇²) e_ψ
///       − l (cos²ψ φ̇² + ψ̇²) u.
template <typename S>
FrameComponents<S> alpha(const S& l, const S& cos_psi, const S& sin_psi, const S& phi_rate,
                         const S& psi_rate, const S& length_rate) {
  const S &c = cos_psi, &s = sin_psi, &fd = phi_rate, &pd = psi_rate, &ld = length_rate;
  return {S(2) * c * ld * fd - S(2) * l * s * fd * pd, S(2) * ld * pd + l * s * c * fd * fd,
          -(l * (c * c * fd * fd + pd * pd))};
}

/// C2, as one coefficient: the rotary part ½ I (ψ̇² + cos²ψ φ̇²) of T gives the velocity terms
///   φ_i: −2 κ_i φ̇_i ψ̇_i,   ψ_i: κ_i φ̇_i²,   l_i: 0,   with κ_i = I_i cos ψ_i sin ψ_i,
/// i.e. −κ_i in G(φ_i, i) and +κ_i in D(ψ_i, i) of the matrix form (V table).
template <typename S>
S rotaryCoefficient(const S& inertia, const S& cos_psi, const S& sin_psi) {
  return inertia * cos_psi * sin_psi;
}

/// C2 as generalized-force terms (φ_i, ψ_i); the l_i term is 0.
template <typename S>
struct AngleTerms {
  S phi, psi;
};

template <typename S>
AngleTerms<S> rotaryVelocityTerms(const S& inertia, const S& cos_psi, const S& sin_psi,
                                  const S& phi_rate, const S& psi_rate) {
  const S k = rotaryCoefficient(inertia, cos_psi, sin_psi);
  return {-(S(2) * k * phi_rate * psi_rate), k * phi_rate * phi_rate};
}

/// The columns of the matrix form: coriolis = D φ̇² + E ψ̇² + 2 G (φ̇ψ̇) + 2 H (l̇φ̇) + 2 F (l̇ψ̇).
enum VelocityMatrix { kD = 0, kE = 1, kG = 2, kH = 3, kF = 4 };

/// The rate products of link j that multiply column j of D, E, G, H, F, with their factor 2:
/// (φ̇², ψ̇², 2 φ̇ψ̇, 2 l̇φ̇, 2 l̇ψ̇), indexed by VelocityMatrix.
template <typename S>
struct RateProducts {
  S p[5];
};

template <typename S>
RateProducts<S> rateProducts(const S& phi_rate, const S& psi_rate, const S& length_rate) {
  const S &fd = phi_rate, &pd = psi_rate, &ld = length_rate;
  return {{fd * fd, pd * pd, S(2) * fd * pd, S(2) * ld * fd, S(2) * ld * pd}};
}

/// The elements of D, E, G, H, F in row (φ_i, ψ_i, l_i), column j: v[row][matrix].
template <typename S>
struct VelocityBlock {
  S v[3][5];
};

/// V1–V15 (docs/model.md §4.3): the projections of link j's α coefficients on the columns
/// of J_i, with μ = μ_ij and Δ = φ_i − φ_j (cos Δ, sin Δ). On the diagonal (j = i: cos Δ = 1,
/// sin Δ = 0) the rotary terms C2 add to G(φ_i) and D(ψ_i) (rotaryCoefficient).
template <typename S>
VelocityBlock<S> velocityBlock(const S& mu, const S& li, const S& ci, const S& si, const S& lj,
                               const S& cj, const S& sj, const S& cd, const S& sd) {
  return {{// φ_i row: projections on l_i cos ψ_i e_φ,i.
           {mu * li * lj * ci * cj * sd,                 // V1  D
            mu * li * lj * ci * cj * sd,                 // V2  E
            -mu * li * lj * ci * sj * cd,                // V3  G
            mu * li * ci * cj * cd,                      // V4  H
            mu * li * ci * sj * sd},                     // V5  F
           // ψ_i row: projections on l_i e_ψ,i.
           {mu * li * lj * si * cj * cd,                 // V6  D
            mu * li * lj * (si * cj * cd - ci * sj),     // V7  E
            mu * li * lj * si * sj * sd,                 // V8  G
            -mu * li * si * cj * sd,                     // V9  H
            mu * li * (si * sj * cd + ci * cj)},         // V10 F
           // l_i row: projections on u_i.
           {-mu * lj * ci * cj * cd,                     // V11 D
            -mu * lj * (ci * cj * cd + si * sj),         // V12 E
            -mu * lj * ci * sj * sd,                     // V13 G
            mu * ci * cj * sd,                           // V14 H
            mu * (si * cj - ci * sj * cd)}}};            // V15 F
}

/// The label of element [row][matrix] of a velocity block, for printing.
inline const char* velocityRuleLabel(int row, int matrix) {
  static const char* const labels[3][5] = {{"V1", "V2", "V3", "V4", "V5"},
                                           {"V6", "V7", "V8", "V9", "V10"},
                                           {"V11", "V12", "V13", "V14", "V15"}};
  return labels[row][matrix];
}

}  // namespace rules
}  // namespace exodyn
