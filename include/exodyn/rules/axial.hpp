// exodyn — rules S1, S2: the axial spring and damper of a link (docs/model.md §7).
// Generic in the scalar.
#pragma once

namespace exodyn {
namespace rules {

/// S1: elastic(l_i) = ∂/∂l_i ½ k_i Δl_i² = k_i (l_i − l0_i) (Δl = l − l0, extension positive;
/// the seed's eq. (1) has the opposite sign). Zero in the angle rows.
template <typename S>
S springForce(const S& stiffness, const S& l, const S& rest_length) {
  return stiffness * (l - rest_length);
}

/// S2: damping(l_i) = ∂R/∂l̇_i of R = Σ ½ c_i l̇_i², i.e. c_i l̇_i. Zero in the angle rows.
template <typename S>
S damperForce(const S& damping, const S& length_rate) {
  return damping * length_rate;
}

/// The power the damper dissipates, c_i l̇_i² (= S2 · l̇_i).
template <typename S>
S damperPower(const S& damping, const S& length_rate) {
  return damperForce(damping, length_rate) * length_rate;
}

}  // namespace rules
}  // namespace exodyn
