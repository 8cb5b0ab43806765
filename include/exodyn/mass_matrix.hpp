// exodyn — the mass matrix M(q) of eqs. (13)–(15), filled by element rules
// (docs/model.md §2, rules M1–M9).
#pragma once

#include <Eigen/Core>

#include "exodyn/data.hpp"
#include "exodyn/detail/checks.hpp"
#include "exodyn/kinematics.hpp"
#include "exodyn/model.hpp"
#include "exodyn/rules/mass.hpp"

namespace exodyn {

/// massMatrix() at the frames already in data (phase two): the diagonal blocks by M3 and,
/// for each link j and each ancestor a of j, the (a, j) block by M4–M9 with μ = γ_j and its
/// transpose; blocks of links on different branches stay zero. O(n · depth).
template <typename Scalar, int N>
const typename DataTpl<Scalar, N>::MatrixQ& massMatrixFromFrames(const ModelTpl<Scalar, N>& model,
                                                                DataTpl<Scalar, N>& data) {
  data.allocateDense(model);  // an on-demand workspace: its one allocation (data.hpp)
  auto& M = data.M;
  M.setZero();
  for (int j = 0; j < model.nlinks(); ++j) {
    const int fj = model.idxPhi(j), pj = model.idxPsi(j), rj = model.idxLength(j);
    const rules::MassDiagonal<Scalar> d =
        rules::massDiagonal(model.muDiag(j), model.link(j).inertia, data.length[j], data.cos_psi[j]);  // M3
    M(fj, fj) = d.phi;
    M(pj, pj) = d.psi;
    M(rj, rj) = d.length;
    const int cols[3] = {fj, pj, rj};
    for (int a = model.parent(j); a != kBase; a = model.parent(a)) {
      Scalar cd, sd;
      detail::cosSinDelta(data, a, j, cd, sd);
      const rules::Block3<Scalar> B =
          rules::massBlock(model.gamma(j), data.length[a], data.cos_psi[a], data.sin_psi[a], data.length[j],
                           data.cos_psi[j], data.sin_psi[j], cd, sd);  // M4–M9, μ_aj = γ_j (M2)
      const int rows[3] = {model.idxPhi(a), model.idxPsi(a), model.idxLength(a)};
      for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c) M(rows[r], cols[c]) = M(cols[c], rows[r]) = B.m[r][c];
    }
  }
  return M;
}

/// Mass matrix M(q) (3n × 3n, block order φ, ψ, l) into data.M, by the element rules of
/// docs/model.md §2 (massMatrixFromFrames after computeFrames).
template <typename Scalar, int N, typename ConfigVector>
const typename DataTpl<Scalar, N>::MatrixQ& massMatrix(const ModelTpl<Scalar, N>& model,
                                                      DataTpl<Scalar, N>& data,
                                                      const Eigen::MatrixBase<ConfigVector>& q) {
  computeFrames(model, data, q);
  return massMatrixFromFrames(model, data);
}

}  // namespace exodyn
