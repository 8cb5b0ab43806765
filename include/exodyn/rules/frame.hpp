// exodyn — rule K1: the frame of a link from its angles (docs/model.md §1).
//
// The element rules (include/exodyn/rules/) are the model's closed-form formulas, each
// written once, generic in the scalar type: double, float, AutoDiffScalar in the library,
// and the symbolic expression type of `exosim equations` (src/cli/symbolic.hpp), which
// prints the same formulas the library evaluates. They take plain values (lengths, cosines,
// mass coefficients) and return small structs, so they need neither Model nor Data nor Eigen.
#pragma once

#include <array>

namespace exodyn {
namespace rules {

/// A 3-vector of any scalar (the symbolic one included: no Eigen NumTraits needed).
template <typename S>
using Vec3 = std::array<S, 3>;

template <typename S>
S dot(const Vec3<S>& a, const Vec3<S>& b) {
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

/// (u, e_φ, e_ψ) of one link: orthonormal, with ∂u/∂φ = cos ψ e_φ and ∂u/∂ψ = e_ψ.
template <typename S>
struct Frame {
  Vec3<S> u, e_phi, e_psi;
};

/// K1 (docs/model.md §1):
///   u   = (cos ψ cos φ, cos ψ sin φ, sin ψ)       rod direction
///   e_φ = (−sin φ, cos φ, 0)
///   e_ψ = (−sin ψ cos φ, −sin ψ sin φ, cos ψ)
template <typename S>
Frame<S> frame(const S& cos_phi, const S& sin_phi, const S& cos_psi, const S& sin_psi) {
  return {{cos_psi * cos_phi, cos_psi * sin_phi, sin_psi},
          {-sin_phi, cos_phi, S(0)},
          {-sin_psi * cos_phi, -sin_psi * sin_phi, cos_psi}};
}

}  // namespace rules
}  // namespace exodyn
