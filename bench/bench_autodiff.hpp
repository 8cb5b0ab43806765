// exodyn benchmarks — the AutoDiff route to the forward dynamics' derivatives: the templated
// forwardDynamicsRecursive on Eigen::AutoDiffScalar with K = 6n fixed-size derivatives
// (q and q̇ seeded), the baseline of computeForwardDynamicsDerivatives (docs/model.md §14).
#pragma once

#include <Eigen/Core>
#include <unsupported/Eigen/AutoDiff>

#include "exodyn/dynamics.hpp"
#include "exodyn/model.hpp"

namespace exodyn_bench {

/// ∂q̈/∂q and ∂q̈/∂q̇ of an n-link model (K = 6n) by forward-mode AD, into J (3n × 6n).
template <int K>
class AutoDiffForward {
 public:
  using AD = Eigen::AutoDiffScalar<Eigen::Matrix<double, K, 1>>;
  using ADVector = Eigen::Matrix<AD, Eigen::Dynamic, 1>;

  explicit AutoDiffForward(const exodyn::Model& model)
      : model_(model.cast<AD>()), data_(model_), q_(model.nq()), qd_(model.nq()), Q_(model.nq()) {}

  template <typename V>
  const Eigen::MatrixXd& run(const V& q, const V& qd, const V& Q, Eigen::MatrixXd& J) {
    const int nq = model_.nq();
    for (int k = 0; k < nq; ++k) {
      q_[k] = AD(q[k], K, k);
      qd_[k] = AD(qd[k], K, nq + k);
      Q_[k] = AD(Q[k], Eigen::Matrix<double, K, 1>::Zero());
    }
    const auto& qdd = exodyn::forwardDynamicsRecursive(model_, data_, q_, qd_, Q_);
    for (int r = 0; r < nq; ++r) J.row(r) = qdd[r].derivatives().transpose();
    return J;
  }

 private:
  exodyn::ModelTpl<AD> model_;
  exodyn::DataTpl<AD> data_;
  ADVector q_, qd_, Q_;
};

}  // namespace exodyn_bench
