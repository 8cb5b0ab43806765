// exodyn — rules M1–M9: the mass coefficients μ and the elements of the mass matrix
// (docs/model.md §2), and the topology they depend on. Generic in the scalar (frame.hpp).
#pragma once

namespace exodyn {
namespace rules {

// ---- topology ---------------------------------------------------------------------------
// `parent(k)` returns link k's parent index, or a negative number for the base.

/// True when `a` is a strict ancestor of `j` (a lies on the path from j to O).
template <typename ParentOf>
bool isAncestor(const ParentOf& parent, int a, int j) {
  for (int k = parent(j); k >= 0; k = parent(k))
    if (k == a) return true;
  return false;
}

/// Which coefficient couples links i and j (M1, M2): μ_ii on the diagonal, γ of the deeper
/// link for an ancestor pair, none for links on different branches.
struct MuRef {
  enum class Kind { Diagonal, Gamma, None };
  Kind kind;
  int link;  ///< the link whose μ_ii (Diagonal) or γ (Gamma) it is; -1 for None
};

template <typename ParentOf>
MuRef muRef(const ParentOf& parent, int i, int j) {
  if (i == j) return {MuRef::Kind::Diagonal, i};
  if (isAncestor(parent, i, j)) return {MuRef::Kind::Gamma, j};
  if (isAncestor(parent, j, i)) return {MuRef::Kind::Gamma, i};
  return {MuRef::Kind::None, -1};
}

/// distal[i] = Σ_{k ∈ desc(i)} m_k for links 0..n−1 in topological order (parents first),
/// by one backward sweep. `distal` must hold n zeros. Sums come out in increasing link order
/// for chains and for trees whose subtrees are contiguous (the printed form of M1, M2).
template <typename ParentOf, typename MassOf, typename Out>
void distalMasses(int n, const ParentOf& parent, const MassOf& mass, Out& distal) {
  for (int i = n - 1; i >= 0; --i) {
    const int p = parent(i);
    if (p >= 0) distal[p] = (mass(i) + distal[i]) + distal[p];
  }
}

/// M1: μ_ii = m_i n_i² + Σ_{k ∈ desc(i)} m_k.
template <typename S>
S muDiag(const S& mass, const S& com_ratio, const S& distal_mass) {
  return mass * com_ratio * com_ratio + distal_mass;
}

/// M2: γ_i = m_i n_i + Σ_{k ∈ desc(i)} m_k (μ_aj = γ_j for every ancestor a of j; also the
/// first-moment coefficient of gravity, G1).
template <typename S>
S gamma(const S& mass, const S& com_ratio, const S& distal_mass) {
  return mass * com_ratio + distal_mass;
}

// ---- elements ---------------------------------------------------------------------------

/// The diagonal of a link's own block (rows/columns φ, ψ, l); its other six elements are 0.
template <typename S>
struct MassDiagonal {
  S phi, psi, length;
};

/// M3, rotary part: ½ I (ψ̇² + cos²ψ φ̇²) contributes diag(I cos²ψ, I, 0).
template <typename S>
MassDiagonal<S> rotaryInertia(const S& inertia, const S& cos_psi) {
  return {inertia * cos_psi * cos_psi, inertia, S(0)};
}

/// M3: the link's own block, μ_ii J_iᵀ J_i + rotary part:
///   M(φ_i, φ_i) = (I_i + μ_ii l_i²) cos²ψ_i,  M(ψ_i, ψ_i) = I_i + μ_ii l_i²,  M(l_i, l_i) = μ_ii.
template <typename S>
MassDiagonal<S> massDiagonal(const S& mu_ii, const S& inertia, const S& l, const S& cos_psi) {
  const MassDiagonal<S> rot = rotaryInertia(inertia, cos_psi);
  return {rot.phi + mu_ii * l * l * cos_psi * cos_psi, rot.psi + mu_ii * l * l, mu_ii};
}

/// A 3×3 block of M: rows (φ_i, ψ_i, l_i), columns (φ_j, ψ_j, l_j).
template <typename S>
struct Block3 {
  S m[3][3];
};

/// M4–M9: the block of links i and j (i ≠ j) coupled by μ = μ_ij, with Δ = φ_i − φ_j given
/// by cos Δ, sin Δ. The primed rules are the unprimed ones with i ↔ j (M is symmetric).
template <typename S>
Block3<S> massBlock(const S& mu, const S& li, const S& ci, const S& si, const S& lj, const S& cj,
                    const S& sj, const S& cd, const S& sd) {
  return {{{mu * li * lj * ci * cj * cd,                    // M4  φφ
            mu * li * lj * ci * sj * sd,                    // M5  φψ
            -mu * li * ci * cj * sd},                       // M6  φl
           {-mu * li * lj * si * cj * sd,                   // M5' ψφ
            mu * li * lj * (si * sj * cd + ci * cj),        // M7  ψψ
            mu * li * (ci * sj - si * cj * cd)},            // M8  ψl
           {mu * lj * ci * cj * sd,                         // M6' lφ
            mu * lj * (si * cj - ci * sj * cd),             // M8' lψ
            mu * (ci * cj * cd + si * sj)}}};               // M9  ll
}

/// The label of element (r, c) of a block (r, c: 0 = φ, 1 = ψ, 2 = l), for printing.
inline const char* massRuleLabel(int r, int c) {
  static const char* const labels[3][3] = {
      {"M4", "M5", "M6"}, {"M5'", "M7", "M8"}, {"M6'", "M8'", "M9"}};
  return labels[r][c];
}

}  // namespace rules
}  // namespace exodyn
