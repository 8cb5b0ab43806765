// exodyn — the preconditions of the algorithms, checked on entry in debug builds
// (docs/api.md, "Preconditions"): argument sizes, and a Data made for the Model.
#pragma once

#include <Eigen/Core>

/// Asserts a precondition (active unless NDEBUG or EIGEN_NO_DEBUG, like eigen_assert).
#ifndef EXODYN_ASSERT
#define EXODYN_ASSERT(cond, msg) eigen_assert((cond) && msg)
#endif

namespace exodyn {
namespace detail {

/// data was constructed from (a model with the links of) `model`.
template <typename Model, typename Data>
void checkData(const Model& model, const Data& data) {
  EXODYN_ASSERT(data.fits(model), "exodyn: Data was made for a model with another number of links");
  (void)model;
  (void)data;
}

/// A vector of generalized coordinates, rates, accelerations or forces: 3n entries.
template <typename Model, typename Vector>
void checkVector(const Model& model, const Eigen::MatrixBase<Vector>& v) {
  EXODYN_ASSERT(v.size() == model.nq(), "exodyn: a q, qd, qdd or Q argument has not 3n entries");
  (void)model;
  (void)v;
}

}  // namespace detail
}  // namespace exodyn
