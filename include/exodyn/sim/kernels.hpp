// exodyn — compiled-in kernels for CVODE's serial vectors and its dense linear solve
// (docs/simulation.md §5.1).
//
// Why: for the state sizes of rod systems (tens of components) a CVODE step is dominated
// by its vector operations and the dense LU, not by the right-hand side; Debian 12's
// libsundials is built without optimization (-O0), which makes those kernels several
// times slower than they need to be. These replacements are plain loops compiled with the
// user's flags. They are installed per vector (its ops table, which CVODE's clones copy)
// and as a SUNLinearSolver of their own, so nothing in SUNDIALS is patched.
#pragma once

#include <nvector/nvector_serial.h>
#include <sundials/sundials_linearsolver.h>
#include <sunmatrix/sunmatrix_dense.h>

#include <Eigen/LU>

#include <cmath>

namespace exodyn {
namespace sim {
namespace detail {
namespace nv {

inline double* data(N_Vector v) { return NV_DATA_S(v); }
inline sunindextype len(N_Vector v) { return NV_LENGTH_S(v); }

inline void linearSum(realtype a, N_Vector x, realtype b, N_Vector y, N_Vector z) {
  const double *xd = data(x), *yd = data(y);
  double* zd = data(z);
  for (sunindextype i = 0, n = len(x); i < n; ++i) zd[i] = a * xd[i] + b * yd[i];
}
inline void constant(realtype c, N_Vector z) {
  double* zd = data(z);
  for (sunindextype i = 0, n = len(z); i < n; ++i) zd[i] = c;
}
inline void prod(N_Vector x, N_Vector y, N_Vector z) {
  const double *xd = data(x), *yd = data(y);
  double* zd = data(z);
  for (sunindextype i = 0, n = len(x); i < n; ++i) zd[i] = xd[i] * yd[i];
}
inline void div(N_Vector x, N_Vector y, N_Vector z) {
  const double *xd = data(x), *yd = data(y);
  double* zd = data(z);
  for (sunindextype i = 0, n = len(x); i < n; ++i) zd[i] = xd[i] / yd[i];
}
inline void scale(realtype c, N_Vector x, N_Vector z) {
  const double* xd = data(x);
  double* zd = data(z);
  for (sunindextype i = 0, n = len(x); i < n; ++i) zd[i] = c * xd[i];
}
inline void abs(N_Vector x, N_Vector z) {
  const double* xd = data(x);
  double* zd = data(z);
  for (sunindextype i = 0, n = len(x); i < n; ++i) zd[i] = std::abs(xd[i]);
}
inline void inv(N_Vector x, N_Vector z) {
  const double* xd = data(x);
  double* zd = data(z);
  for (sunindextype i = 0, n = len(x); i < n; ++i) zd[i] = 1.0 / xd[i];
}
inline void addConst(N_Vector x, realtype b, N_Vector z) {
  const double* xd = data(x);
  double* zd = data(z);
  for (sunindextype i = 0, n = len(x); i < n; ++i) zd[i] = xd[i] + b;
}
inline realtype dotProd(N_Vector x, N_Vector y) {
  const double *xd = data(x), *yd = data(y);
  double s = 0.0;
  for (sunindextype i = 0, n = len(x); i < n; ++i) s += xd[i] * yd[i];
  return s;
}
inline realtype maxNorm(N_Vector x) {
  const double* xd = data(x);
  double m = 0.0;
  for (sunindextype i = 0, n = len(x); i < n; ++i) m = std::max(m, std::abs(xd[i]));
  return m;
}
inline realtype wrmsNorm(N_Vector x, N_Vector w) {
  const double *xd = data(x), *wd = data(w);
  double s = 0.0;
  const sunindextype n = len(x);
  for (sunindextype i = 0; i < n; ++i) s += (xd[i] * wd[i]) * (xd[i] * wd[i]);
  return std::sqrt(s / static_cast<double>(n));
}
inline realtype wrmsNormMask(N_Vector x, N_Vector w, N_Vector id) {
  const double *xd = data(x), *wd = data(w), *idd = data(id);
  double s = 0.0;
  const sunindextype n = len(x);
  for (sunindextype i = 0; i < n; ++i)
    if (idd[i] > 0.0) s += (xd[i] * wd[i]) * (xd[i] * wd[i]);
  return std::sqrt(s / static_cast<double>(n));
}
inline realtype minValue(N_Vector x) {
  const double* xd = data(x);
  double m = xd[0];
  for (sunindextype i = 1, n = len(x); i < n; ++i) m = std::min(m, xd[i]);
  return m;
}
inline void compare(realtype c, N_Vector x, N_Vector z) {
  const double* xd = data(x);
  double* zd = data(z);
  for (sunindextype i = 0, n = len(x); i < n; ++i) zd[i] = std::abs(xd[i]) >= c ? 1.0 : 0.0;
}
/// z = Σ c_k X_k (z may alias X_0, as CVODE uses it).
inline int linearCombination(int nv, realtype* c, N_Vector* X, N_Vector z) {
  double* zd = data(z);
  const sunindextype n = len(z);
  const double* x0 = data(X[0]);
  for (sunindextype i = 0; i < n; ++i) zd[i] = c[0] * x0[i];
  for (int k = 1; k < nv; ++k) {
    const double* xk = data(X[k]);
    for (sunindextype i = 0; i < n; ++i) zd[i] += c[k] * xk[i];
  }
  return 0;
}
/// Z_k = a_k x + Y_k.
inline int scaleAddMulti(int nv, realtype* a, N_Vector x, N_Vector* Y, N_Vector* Z) {
  const double* xd = data(x);
  const sunindextype n = len(x);
  for (int k = 0; k < nv; ++k) {
    const double* yd = data(Y[k]);
    double* zd = data(Z[k]);
    for (sunindextype i = 0; i < n; ++i) zd[i] = a[k] * xd[i] + yd[i];
  }
  return 0;
}

}  // namespace nv

/// Installs the kernels above in a serial vector's ops table; CVODE's clones inherit them.
inline void useCompiledKernels(N_Vector v) {
  N_VEnableFusedOps_Serial(v, SUNTRUE);
  N_Vector_Ops o = v->ops;
  o->nvlinearsum = nv::linearSum;
  o->nvconst = nv::constant;
  o->nvprod = nv::prod;
  o->nvdiv = nv::div;
  o->nvscale = nv::scale;
  o->nvabs = nv::abs;
  o->nvinv = nv::inv;
  o->nvaddconst = nv::addConst;
  o->nvdotprod = nv::dotProd;
  o->nvmaxnorm = nv::maxNorm;
  o->nvwrmsnorm = nv::wrmsNorm;
  o->nvwrmsnormmask = nv::wrmsNormMask;
  o->nvmin = nv::minValue;
  o->nvcompare = nv::compare;
  o->nvlinearcombination = nv::linearCombination;
  o->nvscaleaddmulti = nv::scaleAddMulti;
}

/// A dense direct SUNLinearSolver backed by Eigen's partial-pivoting LU, for CVODE's
/// Newton matrix I − γJ (stored by CVODE in a SUNDenseMatrix, column-major).
struct EigenDenseSolver {
  Eigen::PartialPivLU<Eigen::MatrixXd> lu;
  Eigen::VectorXd x;
  long last_flag = 0;

  static EigenDenseSolver* self(SUNLinearSolver S) { return static_cast<EigenDenseSolver*>(S->content); }
  static SUNLinearSolver_Type getType(SUNLinearSolver) { return SUNLINEARSOLVER_DIRECT; }
  static SUNLinearSolver_ID getId(SUNLinearSolver) { return SUNLINEARSOLVER_CUSTOM; }
  static int initialize(SUNLinearSolver) { return SUNLS_SUCCESS; }
  static int setup(SUNLinearSolver S, SUNMatrix A) {
    const sunindextype n = SM_ROWS_D(A);
    const Eigen::Map<const Eigen::MatrixXd> M(SM_DATA_D(A), n, n);
    EigenDenseSolver* me = self(S);
    me->lu.compute(M);
    // A zero pivot makes the LU singular: report it as recoverable so CVODE retries.
    const double d = me->lu.matrixLU().diagonal().cwiseAbs().minCoeff();
    me->last_flag = (d > 0.0 && std::isfinite(d)) ? SUNLS_SUCCESS : SUNLS_LUFACT_FAIL;
    return me->last_flag == SUNLS_SUCCESS ? SUNLS_SUCCESS : 1;
  }
  static int solve(SUNLinearSolver S, SUNMatrix, N_Vector x, N_Vector b, realtype) {
    EigenDenseSolver* me = self(S);
    const sunindextype n = NV_LENGTH_S(b);
    Eigen::Map<Eigen::VectorXd> xv(NV_DATA_S(x), n);
    const Eigen::Map<const Eigen::VectorXd> bv(NV_DATA_S(b), n);
    me->x.noalias() = me->lu.solve(bv);
    xv = me->x;
    return SUNLS_SUCCESS;
  }
  static sunindextype lastFlag(SUNLinearSolver S) { return self(S)->last_flag; }
  static int freeSolver(SUNLinearSolver S) {
    delete self(S);
    S->content = nullptr;
    SUNLinSolFreeEmpty(S);
    return SUNLS_SUCCESS;
  }

  /// A new solver for n × n systems (nullptr on failure); SUNLinSolFree releases it.
  static SUNLinearSolver create(sunindextype n, SUNContext ctx) {
    SUNLinearSolver S = SUNLinSolNewEmpty(ctx);
    if (!S) return nullptr;
    auto* me = new EigenDenseSolver;
    me->lu = Eigen::PartialPivLU<Eigen::MatrixXd>(n);
    me->x.setZero(n);
    S->content = me;
    S->ops->gettype = getType;
    S->ops->getid = getId;
    S->ops->initialize = initialize;
    S->ops->setup = setup;
    S->ops->solve = solve;
    S->ops->lastflag = lastFlag;
    S->ops->free = freeSolver;
    return S;
  }
};

}  // namespace detail
}  // namespace sim
}  // namespace exodyn
