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
#include "exodyn/rules/velocity.hpp"

namespace exodyn {

template <typename Scalar, int N = Eigen::Dynamic>
struct VelocityMatricesTpl {
  using Matrix = Eigen::Matrix<Scalar, dofsOf(N), N>;
  Matrix D, E, G, H, F;

  explicit VelocityMatricesTpl(const ModelTpl<Scalar, N>& model) {
    for (Matrix* m : {&D, &E, &G, &H, &F}) m->setZero(model.nq(), model.nlinks());
  }

  /// The coriolis vector from the matrices and the rates (the rate products of each link by
  /// rules::rateProducts).
  template <typename TangentVector>
  Eigen::Matrix<Scalar, dofsOf(N), 1> apply(const ModelTpl<Scalar, N>& model,
                                            const Eigen::MatrixBase<TangentVector>& qd) const {
    const int n = model.nlinks();
    Eigen::Matrix<Scalar, N, 5> p(n, 5);
    for (int j = 0; j < n; ++j) {
      const rules::RateProducts<Scalar> r = rules::rateProducts(
          Scalar(qd[model.idxPhi(j)]), Scalar(qd[model.idxPsi(j)]), Scalar(qd[model.idxLength(j)]));
      for (int v = 0; v < 5; ++v) p(j, v) = r.p[v];
    }
    return D * p.col(rules::kD) + E * p.col(rules::kE) + G * p.col(rules::kG) + H * p.col(rules::kH) +
           F * p.col(rules::kF);
  }
};

/// Fills the velocity matrices at the frames in data (phase two) by rules V1–V15
/// (docs/model.md §4.3): for a row of link i and a column of link j with μ = μ_ij,
/// Δ = φ_i − φ_j, plus the rotary terms C2 of link i on the diagonal.
template <typename Scalar, int N>
void velocityMatricesFromFrames(const ModelTpl<Scalar, N>& model, const DataTpl<Scalar, N>& data,
                                VelocityMatricesTpl<Scalar, N>& V) {
  const int n = model.nlinks();
  typename VelocityMatricesTpl<Scalar, N>::Matrix* mats[5];
  mats[rules::kD] = &V.D;
  mats[rules::kE] = &V.E;
  mats[rules::kG] = &V.G;
  mats[rules::kH] = &V.H;
  mats[rules::kF] = &V.F;
  for (int i = 0; i < n; ++i) {
    const int rows[3] = {model.idxPhi(i), model.idxPsi(i), model.idxLength(i)};
    for (int j = 0; j < n; ++j) {
      Scalar cd, sd;
      detail::cosSinDelta(data, i, j, cd, sd);
      const rules::VelocityBlock<Scalar> B =
          rules::velocityBlock(model.mu(i, j), data.length[i], data.cos_psi[i], data.sin_psi[i], data.length[j],
                               data.cos_psi[j], data.sin_psi[j], cd, sd);  // V1–V15
      for (int r = 0; r < 3; ++r)
        for (int v = 0; v < 5; ++v) (*mats[v])(rows[r], j) = B.v[r][v];
    }
    // C2: −κ_i in G(φ_i, i), +κ_i in D(ψ_i, i).
    const Scalar k = rules::rotaryCoefficient(model.link(i).inertia, data.cos_psi[i], data.sin_psi[i]);
    V.G(rows[0], i) -= k;
    V.D(rows[1], i) += k;
  }
}

/// The velocity matrices at q (computeFrames, then velocityMatricesFromFrames).
template <typename Scalar, int N, typename ConfigVector>
void velocityMatrices(const ModelTpl<Scalar, N>& model, DataTpl<Scalar, N>& data,
                      const Eigen::MatrixBase<ConfigVector>& q, VelocityMatricesTpl<Scalar, N>& V) {
  computeFrames(model, data, q);
  velocityMatricesFromFrames(model, data, V);
}

}  // namespace exodyn
