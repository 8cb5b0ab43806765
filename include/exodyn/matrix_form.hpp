// exodyn — the paper's matrix form (13)–(15): the velocity terms as coefficient matrices
// multiplying vectors of rate products (docs/model.md §4, rules V1–V15).
//
//   coriolis = D φ̇² + E ψ̇² + 2 G (φ̇ψ̇) + 2 H (l̇φ̇) + 2 F (l̇ψ̇)
//
// where φ̇² = (φ̇_1², …, φ̇_n²)ᵀ etc. and D, E, G, H, F are 3n × n (rows in the block order
// φ, ψ, l of q; column j = the rates of link j). Every velocity term is a product of two
// rates of the same link j (the rod vector's acceleration, C1), so there are no l̇² terms
// and no cross-link rate products. The seed groups these terms differently in (13)–(15);
// this split is exodyn's reference (docs/model.md §4.3).
#pragma once

#include <Eigen/Core>

#include "exodyn/data.hpp"
#include "exodyn/kinematics.hpp"
#include "exodyn/model.hpp"

namespace exodyn {

template <typename Scalar, int N = Eigen::Dynamic>
struct VelocityMatricesTpl {
  using Matrix = Eigen::Matrix<Scalar, dofsOf(N), N>;
  Matrix D, E, G, H, F;

  explicit VelocityMatricesTpl(const ModelTpl<Scalar, N>& model) {
    for (Matrix* m : {&D, &E, &G, &H, &F}) m->setZero(model.nq(), model.nlinks());
  }

  /// The coriolis vector from the matrices and the rates.
  template <typename TangentVector>
  Eigen::Matrix<Scalar, dofsOf(N), 1> apply(const ModelTpl<Scalar, N>& model,
                                            const Eigen::MatrixBase<TangentVector>& qd) const {
    const int n = model.nlinks();
    const auto fd = qd.segment(0, n), pd = qd.segment(n, n), ld = qd.segment(2 * n, n);
    return D * fd.cwiseAbs2() + E * pd.cwiseAbs2() + Scalar(2) * (G * fd.cwiseProduct(pd)) +
           Scalar(2) * (H * ld.cwiseProduct(fd)) + Scalar(2) * (F * ld.cwiseProduct(pd));
  }
};

/// Fills the velocity matrices at q by rules V1–V15 (docs/model.md §4.3): for a row of
/// link i and a column of link j with μ = μ_ij, Δ = φ_i − φ_j, plus the rotary terms of
/// link i on the diagonal.
template <typename Scalar, int N, typename ConfigVector>
void velocityMatrices(const ModelTpl<Scalar, N>& model, DataTpl<Scalar, N>& data,
                      const Eigen::MatrixBase<ConfigVector>& q, VelocityMatricesTpl<Scalar, N>& V) {
  computeFrames(model, data, q);
  const int n = model.nlinks();
  for (int i = 0; i < n; ++i) {
    const Scalar &ci = data.cos_psi[i], &si = data.sin_psi[i], &li = data.length[i];
    const int f = model.idxPhi(i), p = model.idxPsi(i), r = model.idxLength(i);
    for (int j = 0; j < n; ++j) {
      const Scalar mu = model.mu(i, j);
      const Scalar &cj = data.cos_psi[j], &sj = data.sin_psi[j], &lj = data.length[j];
      const Scalar cd = data.cos_phi[i] * data.cos_phi[j] + data.sin_phi[i] * data.sin_phi[j];
      const Scalar sd = data.sin_phi[i] * data.cos_phi[j] - data.cos_phi[i] * data.sin_phi[j];
      // φ_i row: projections on l_i cos ψ_i e_phi_i.
      V.D(f, j) = mu * li * lj * ci * cj * sd;         // V1
      V.E(f, j) = mu * li * lj * ci * cj * sd;         // V2
      V.G(f, j) = -mu * li * lj * ci * sj * cd;        // V3
      V.H(f, j) = mu * li * ci * cj * cd;              // V4
      V.F(f, j) = mu * li * ci * sj * sd;              // V5
      // ψ_i row: projections on l_i e_psi_i.
      V.D(p, j) = mu * li * lj * si * cj * cd;                // V6
      V.E(p, j) = mu * li * lj * (si * cj * cd - ci * sj);    // V7
      V.G(p, j) = mu * li * lj * si * sj * sd;                // V8
      V.H(p, j) = -mu * li * si * cj * sd;                    // V9
      V.F(p, j) = mu * li * (si * sj * cd + ci * cj);         // V10
      // l_i row: projections on u_i.
      V.D(r, j) = -mu * lj * ci * cj * cd;            // V11
      V.E(r, j) = -mu * lj * (ci * cj * cd + si * sj);  // V12
      V.G(r, j) = -mu * lj * ci * sj * sd;            // V13
      V.H(r, j) = mu * ci * cj * sd;                  // V14
      V.F(r, j) = mu * (si * cj - ci * sj * cd);      // V15
    }
    // Rotary terms of ½ I_i (ψ̇² + cos²ψ φ̇²) (C2): −2 I s c φ̇ψ̇ in φ_i, I s c φ̇² in ψ_i.
    const Scalar& I = model.link(i).inertia;
    V.G(f, i) -= I * si * ci;
    V.D(p, i) += I * si * ci;
  }
}

}  // namespace exodyn
