// exodyn — the mass matrix M(q) of eqs. (13)–(15), filled by element rules
// (docs/model.md §2, rules M1–M9).
#pragma once

#include <Eigen/Core>

#include "exodyn/data.hpp"
#include "exodyn/kinematics.hpp"
#include "exodyn/model.hpp"

namespace exodyn {
namespace detail {

/// Off-diagonal block of links a (an ancestor) and j: rows (φ_a, ψ_a, l_a), columns
/// (φ_j, ψ_j, l_j), coefficient μ_aj = γ_j (rule M2). Δ = φ_a − φ_j. Rules M4–M9.
template <typename Scalar, int N>
void fillMassBlock(const ModelTpl<Scalar, N>& model, DataTpl<Scalar, N>& data, int a, int j,
                   const Scalar& mu) {
  const Scalar cd = data.cos_phi[a] * data.cos_phi[j] + data.sin_phi[a] * data.sin_phi[j];  // cos Δ
  const Scalar sd = data.sin_phi[a] * data.cos_phi[j] - data.cos_phi[a] * data.sin_phi[j];  // sin Δ
  const Scalar &ca = data.cos_psi[a], &sa = data.sin_psi[a];
  const Scalar &cj = data.cos_psi[j], &sj = data.sin_psi[j];
  const Scalar &la = data.length[a], &lj = data.length[j];
  const int fa = model.idxPhi(a), pa = model.idxPsi(a), ra = model.idxLength(a);
  const int fj = model.idxPhi(j), pj = model.idxPsi(j), rj = model.idxLength(j);
  auto& M = data.M;
  M(fa, fj) = mu * la * lj * ca * cj * cd;             // M4  φφ
  M(fa, pj) = mu * la * lj * ca * sj * sd;             // M5  φψ
  M(fa, rj) = -mu * la * ca * cj * sd;                 // M6  φl
  M(pa, fj) = -mu * la * lj * sa * cj * sd;            // M5' ψφ (M5 with a ↔ j)
  M(pa, pj) = mu * la * lj * (sa * sj * cd + ca * cj);  // M7  ψψ
  M(pa, rj) = mu * la * (ca * sj - sa * cj * cd);      // M8  ψl
  M(ra, fj) = mu * lj * ca * cj * sd;                  // M6' lφ (M6 with a ↔ j)
  M(ra, pj) = mu * lj * (sa * cj - ca * sj * cd);      // M8' lψ (M8 with a ↔ j)
  M(ra, rj) = mu * (ca * cj * cd + sa * sj);           // M9  ll
  // Symmetry: block (j, a) is the transpose.
  const int ra_[3] = {fa, pa, ra}, rj_[3] = {fj, pj, rj};
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) M(rj_[c], ra_[r]) = M(ra_[r], rj_[c]);
}

/// massMatrix() at the frames already in data.
template <typename Scalar, int N>
void massMatrixFromFrames(const ModelTpl<Scalar, N>& model, DataTpl<Scalar, N>& data) {
  data.M.setZero();
  for (int j = 0; j < model.nlinks(); ++j) {
    // M3: the link's own block is diagonal, the frame being orthonormal.
    const Scalar& I = model.link(j).inertia;
    const Scalar& l = data.length[j];
    const Scalar c2 = data.cos_psi[j] * data.cos_psi[j];
    const Scalar angular = model.muDiag(j) * l * l + I;
    data.M(model.idxPhi(j), model.idxPhi(j)) = angular * c2;
    data.M(model.idxPsi(j), model.idxPsi(j)) = angular;
    data.M(model.idxLength(j), model.idxLength(j)) = model.muDiag(j);
    for (int a = model.parent(j); a != kBase; a = model.parent(a))
      fillMassBlock(model, data, a, j, model.gamma(j));
  }
}

}  // namespace detail

/// Mass matrix M(q) (3n × 3n, block order φ, ψ, l) into data.M, by the element rules of
/// docs/model.md §2: diagonal blocks by M3, the block of an ancestor pair by M4–M9 with
/// μ = γ of the deeper link, zero blocks for links on different branches. O(n · depth).
template <typename Scalar, int N, typename ConfigVector>
const typename DataTpl<Scalar, N>::MatrixQ& massMatrix(const ModelTpl<Scalar, N>& model,
                                                      DataTpl<Scalar, N>& data,
                                                      const Eigen::MatrixBase<ConfigVector>& q) {
  computeFrames(model, data, q);
  detail::massMatrixFromFrames(model, data);
  return data.M;
}

}  // namespace exodyn
