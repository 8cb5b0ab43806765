// exodyn — the two SUNDIALS integrators behind exodyn::sim::Simulator, one interface
// (docs/simulation.md §5): CVODE (BDF with a dense or a preconditioned matrix-free Krylov
// Newton solver, §5.4, or Adams–Moulton with fixed-point iteration) and ARKODE's ERKStep (adaptive embedded explicit Runge–Kutta of
// order 5 or 8). Target exodyn::sim.
#pragma once

#include <arkode/arkode_erkstep.h>
#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <cvode/cvode_ls.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunlinsol/sunlinsol_spgmr.h>
#include <sunmatrix/sunmatrix_dense.h>
#include <sunnonlinsol/sunnonlinsol_fixedpoint.h>

#include <algorithm>
#include <cstdlib>
#include <memory>
#include <string>
#include <type_traits>

#include "exodyn/sim/kernels.hpp"
#include "exodyn/sim/options.hpp"

namespace exodyn {
namespace sim {
namespace detail {

struct SunDeleter {
  void operator()(std::remove_pointer_t<SUNContext> * p) const { SUNContext ctx = p; SUNContext_Free(&ctx); }
  void operator()(std::remove_pointer_t<N_Vector> * p) const { N_VDestroy(p); }
  void operator()(std::remove_pointer_t<SUNMatrix> * p) const { SUNMatDestroy(p); }
  void operator()(std::remove_pointer_t<SUNLinearSolver> * p) const { SUNLinSolFree(p); }
  void operator()(std::remove_pointer_t<SUNNonlinearSolver> * p) const { SUNNonlinSolFree(p); }
};
template <typename T>
using SunPtr = std::unique_ptr<std::remove_pointer_t<T>, SunDeleter>;

// CVODE's and ARKODE's return codes share their values for everything the Simulator tells
// apart (success, the stop time, the failures of flagMeaning).
static_assert(CV_SUCCESS == ARK_SUCCESS && CV_TSTOP_RETURN == ARK_TSTOP_RETURN &&
                  CV_TOO_MUCH_WORK == ARK_TOO_MUCH_WORK && CV_TOO_MUCH_ACC == ARK_TOO_MUCH_ACC &&
                  CV_ERR_FAILURE == ARK_ERR_FAILURE && CV_RHSFUNC_FAIL == ARK_RHSFUNC_FAIL &&
                  CV_FIRST_RHSFUNC_ERR == ARK_FIRST_RHSFUNC_ERR &&
                  CV_REPTD_RHSFUNC_ERR == ARK_REPTD_RHSFUNC_ERR &&
                  CV_UNREC_RHSFUNC_ERR == ARK_UNREC_RHSFUNC_ERR,
              "CVODE and ARKODE return codes differ");

inline std::string flagMeaning(int flag) {
  switch (flag) {
    case CV_TOO_MUCH_WORK: return "too many steps";
    case CV_TOO_MUCH_ACC: return "the requested accuracy cannot be reached";
    case CV_ERR_FAILURE: return "repeated error-test failures (or |h| = h_min)";
    case CV_CONV_FAILURE: return "repeated nonlinear-solver convergence failures";
    case CV_LSETUP_FAIL: return "the linear solver setup failed";
    case CV_LSOLVE_FAIL: return "the linear solve failed";
    case CV_RHSFUNC_FAIL: return "the right-hand side failed unrecoverably";
    case CV_FIRST_RHSFUNC_ERR: return "the right-hand side failed at the first call";
    case CV_REPTD_RHSFUNC_ERR: return "the right-hand side failed repeatedly (mass matrix not positive definite)";
    case CV_UNREC_RHSFUNC_ERR: return "the right-hand side failed and could not recover";
    case CV_TOO_CLOSE: return "t_end is too close to t_start";
    default: return "integrator error";
  }
}

/// ARKODE's Butcher table of an ERK order (5: Dormand–Prince 7-stage 5(4), 8: Fehlberg
/// 13-stage 8(7)); ARKODE_ERK_NONE for any other order. (ARKODE 5.4's Verner 6(5),
/// ARKODE_VERNER_8_5_6, missed its tolerance by orders of magnitude on the three-link leg:
/// not offered.)
inline ARKODE_ERKTableID erkTable(int order) {
  switch (order) {
    case 5: return ARKODE_DORMAND_PRINCE_7_4_5;
    case 8: return ARKODE_FEHLBERG_13_7_8;
    default: return ARKODE_ERK_NONE;
  }
}

/// BDF's Krylov solver (docs/simulation.md §5.4): the preconditioner's setup and solve
/// (CVODE's callbacks, on the integrator's user data), the Jacobian-vector products being
/// CVODE's difference quotients (one right-hand side each).
struct KrylovHooks {
  CVLsPrecSetupFn setup = nullptr;
  CVLsPrecSolveFn solve = nullptr;
};

/// One run's integrator: CVODE or ERKStep behind the calls the Simulator makes. Owns the
/// integrator memory and its solver objects (RAII). Method must be resolved (not Auto).
class Integrator {
 public:
  using Method = SimulationOptions::Method;
  using RhsFn = int (*)(double, N_Vector, N_Vector, void*);
  using ErrFn = void (*)(int, const char*, const char*, char*, void*);

  explicit Integrator(Method m) : method_(m) {}
  ~Integrator() {
    if (!mem_) return;
    if (erk()) ERKStepFree(&mem_);
    else CVodeFree(&mem_);
  }
  Integrator(const Integrator&) = delete;
  Integrator& operator=(const Integrator&) = delete;

  bool erk() const { return method_ == Method::ERK; }
  Method method() const { return method_; }
  /// The integrator memory (CVODE's or ARKODE's), for RunHooks::attach (sensitivity.hpp).
  void* memory() const { return mem_; }
  const char* name() const { return erk() ? "ARKODE" : "CVODE"; }

  /// Creates and configures the integrator; "" on success, else what failed. BDF with
  /// `krylov` (its callbacks) uses SPGMR, without it the dense solver.
  std::string setup(const SimulationOptions& o, RhsFn f, ErrFn err, void* user, N_Vector y, SUNContext ctx,
                    const KrylovHooks* krylov = nullptr) {
    const int ns = static_cast<int>(NV_LENGTH_S(y));
    int flag = 0;
    SunPtr<N_Vector> av;
    if (!o.atol_vector.empty()) {
      av.reset(N_VNew_Serial(ns, ctx));
      if (!av) return "N_VNew_Serial failed";
      std::copy(o.atol_vector.begin(), o.atol_vector.end(), N_VGetArrayPointer(av.get()));
    }
    if (erk()) {
      mem_ = ERKStepCreate(f, o.t_start, y, ctx);
      if (!mem_) return "ERKStepCreate failed";
      ERKStepSetErrHandlerFn(mem_, err, user);
      flag = ERKStepSetUserData(mem_, user);
      if (flag == 0) flag = av ? ERKStepSVtolerances(mem_, o.rtol, av.get()) : ERKStepSStolerances(mem_, o.rtol, o.atol);
      if (flag == 0) flag = ERKStepSetTableNum(mem_, erkTable(o.order));
      // Cubic Hermite: the work integrals' quadrature nodes cost no right-hand side (degrees 4
      // and 5 evaluate one or two more per step); samples are step ends (Simulator).
      if (flag == 0) flag = ERKStepSetInterpolantDegree(mem_, 3);
      if (flag == 0) flag = ERKStepSetMaxNumSteps(mem_, -1);  // budget enforced by the Simulator
      if (flag == 0 && o.max_step > 0) flag = ERKStepSetMaxStep(mem_, o.max_step);
      if (flag == 0) flag = ERKStepSetMaxHnilWarns(mem_, -1);
      if (flag == 0) flag = ERKStepSetStopTime(mem_, o.t_end);
      return flag == 0 ? "" : "ARKODE setup failed: " + flagName(flag);
    }
    mem_ = CVodeCreate(method_ == Method::BDF ? CV_BDF : CV_ADAMS, ctx);
    if (!mem_) return "CVodeCreate failed";
    CVodeSetErrHandlerFn(mem_, err, user);
    flag = CVodeInit(mem_, f, o.t_start, y);
    if (flag == 0) flag = CVodeSetUserData(mem_, user);
    if (flag == 0) flag = av ? CVodeSVtolerances(mem_, o.rtol, av.get()) : CVodeSStolerances(mem_, o.rtol, o.atol);
    if (flag == 0 && method_ == Method::BDF && krylov) {
      // Left-preconditioned GMRES, Krylov dimension 5 (CVODE's default; measured, §5.4).
      LS_.reset(SUNLinSol_SPGMR(y, SUN_PREC_LEFT, 0, ctx));
      if (!LS_) return "SPGMR linear solver creation failed";
      flag = CVodeSetLinearSolver(mem_, LS_.get(), nullptr);
      if (flag == 0) flag = CVodeSetPreconditioner(mem_, krylov->setup, krylov->solve);
    } else if (flag == 0 && method_ == Method::BDF) {
      A_.reset(SUNDenseMatrix(ns, ns, ctx));
      LS_.reset(EigenDenseSolver::create(ns, ctx));
      if (!A_ || !LS_) return "dense matrix / linear solver creation failed";
      flag = CVodeSetLinearSolver(mem_, LS_.get(), A_.get());
    } else if (flag == 0) {
      NLS_.reset(SUNNonlinSol_FixedPoint(y, 0, ctx));
      if (!NLS_) return "fixed-point solver creation failed";
      flag = CVodeSetNonlinearSolver(mem_, NLS_.get());
    }
    if (flag == 0) flag = CVodeSetMaxNumSteps(mem_, -1);  // budget enforced by the Simulator
    if (flag == 0 && o.max_step > 0) flag = CVodeSetMaxStep(mem_, o.max_step);
    if (flag == 0) flag = CVodeSetStopTime(mem_, o.t_end);
    if (flag == 0) flag = CVodeSetMaxHnilWarns(mem_, -1);
    return flag == 0 ? "" : "CVODE setup failed: " + flagName(flag);
  }

  /// The stop time (ERK: each output time, so that samples are step ends).
  void setStopTime(double t) {
    if (erk()) ERKStepSetStopTime(mem_, t);
    else CVodeSetStopTime(mem_, t);
  }
  /// One internal step towards tout; the return code of CVode / ERKStepEvolve.
  int step(double tout, N_Vector y, double* tret) {
    return erk() ? ERKStepEvolve(mem_, tout, y, tret, ARK_ONE_STEP) : CVode(mem_, tout, y, tret, CV_ONE_STEP);
  }
  /// The interpolant of the last step at t into y.
  int dky(double t, N_Vector y) { return erk() ? ERKStepGetDky(mem_, t, 0, y) : CVodeGetDky(mem_, t, 0, y); }
  bool errWeightsAndLocalErrors(N_Vector ewt, N_Vector ele) {
    if (erk()) return ERKStepGetErrWeights(mem_, ewt) == 0 && ERKStepGetEstLocalErrors(mem_, ele) == 0;
    return CVodeGetErrWeights(mem_, ewt) == 0 && CVodeGetEstLocalErrors(mem_, ele) == 0;
  }

  std::string flagName(int flag) const {
    char* s = erk() ? ERKStepGetReturnFlagName(flag) : CVodeGetReturnFlagName(flag);
    std::string out = s ? s : (erk() ? "ARK_UNKNOWN" : "CV_UNKNOWN");
    std::free(s);
    return out;
  }

  void collectStats(SimulationStats& s) const {
    if (erk()) {
      long nfe = 0;
      ERKStepGetNumSteps(mem_, &s.steps);
      ERKStepGetNumRhsEvals(mem_, &nfe);
      s.rhs_evals = nfe;
      ERKStepGetNumErrTestFails(mem_, &s.err_test_fails);
      return;
    }
    CVodeGetNumSteps(mem_, &s.steps);
    CVodeGetNumRhsEvals(mem_, &s.rhs_evals);
    CVodeGetNumErrTestFails(mem_, &s.err_test_fails);
    CVodeGetNumNonlinSolvIters(mem_, &s.nonlin_iters);
    CVodeGetNumNonlinSolvConvFails(mem_, &s.nonlin_conv_fails);
    if (CVodeGetNumJacEvals(mem_, &s.jac_evals) != CV_SUCCESS) s.jac_evals = 0;
    if (CVodeGetNumLinRhsEvals(mem_, &s.lin_rhs_evals) != CV_SUCCESS) s.lin_rhs_evals = 0;
    if (method_ != Method::BDF || A_) return;  // the counters below are the Krylov solver's
    CVodeGetNumLinIters(mem_, &s.lin_iters);
    CVodeGetNumPrecEvals(mem_, &s.prec_evals);
    CVodeGetNumPrecSolves(mem_, &s.prec_solves);
    CVodeGetNumJtimesEvals(mem_, &s.jtimes_evals);
  }

 private:
  Method method_;
  void* mem_ = nullptr;
  SunPtr<SUNMatrix> A_;
  SunPtr<SUNLinearSolver> LS_;
  SunPtr<SUNNonlinearSolver> NLS_;
};

}  // namespace detail
}  // namespace sim
}  // namespace exodyn
