// exodyn::sim — what a simulation is asked to do and what it reports (docs/simulation.md §1,
// §5, §6): the options, the state layout, the status, statistics and result types.
//
// No SUNDIALS here (standard library and exodyn's Eigen-only headers): exosim reads a
// config's `simulation:` block into a SimulationOptions without linking CVODE.
#pragma once

#include <cmath>
#include <csignal>
#include <limits>
#include <string>
#include <vector>

#include "exodyn/inputs.hpp"
#include "exodyn/names.hpp"

namespace exodyn {
namespace sim {

struct SimulationOptions {
  /// The integrator (docs/simulation.md §5): CVODE's BDF (stiff) or Adams–Moulton, ARKODE's
  /// adaptive explicit Runge–Kutta of `order` (ERK), or Auto: BDF or Adams, chosen per run by
  /// the rule of chooseMethod().
  enum class Method { BDF, Adams, ERK, Auto };
  /// BDF's linear solver for the Newton matrix I − γJ (docs/simulation.md §5.4): Dense
  /// (CVODE's difference-quotient Jacobian, an LU: O(n³) per factorization, O(n²) memory),
  /// Krylov (matrix-free preconditioned GMRES, O(n) per step and in memory,
  /// sim/krylov.hpp), or Auto: chosen by the state size (chooseLinearSolver). Adams and ERK
  /// solve no linear system and ignore it.
  enum class LinearSolver { Dense, Krylov, Auto };
  double t_start = 0.0;
  double t_end = 1.0;     ///< [s]
  double dt_out = 0.01;   ///< output sample period [s]
  Method method = Method::BDF;
  LinearSolver linear_solver = LinearSolver::Auto;
  /// ERK: the order of the embedded pair, 5 (Dormand–Prince 5(4)) or 8 (Fehlberg 8(7)).
  int order = 5;
  double rtol = 1e-8;
  double atol = 1e-10;              ///< scalar absolute tolerance
  std::vector<double> atol_vector;  ///< per state component [q_f; q̇_f], overrides atol if set
  double max_step = 0.0;            ///< 0: no limit [s]
  long max_steps = 10000000;        ///< total step budget over the run
  /// Stop when |cos ψ_i| falls below this (the angle chart's pole, docs/simulation.md §4).
  double cos_psi_margin = 1e-3;
  /// Stop when l_i falls below this fraction of l0_i.
  double length_margin = 0.01;
  /// If set, checked before every internal step: non-zero stops the run (status Stopped)
  /// between output samples. For a signal handler's flag (exosim's SIGINT); the samples
  /// already emitted are the result.
  const volatile std::sig_atomic_t* stop_flag = nullptr;
};

/// The ERK orders ARKODE has a built-in embedded table for (sim/integrators.hpp).
inline bool erkOrderValid(int order) { return order == 5 || order == 8; }

/// The largest number of output samples (t_end − t_start) / dt_out: the sample times stay
/// exact integers of a double (and of a long).
constexpr double kMaxOutputSamples = 1e15;

/// The admissible range of a numeric option: finite, above `lo` (or at it, if lo_included)
/// and below `hi` (excluded; +inf: no bound). optionBounds() is the one list of these rules:
/// checkOptions() applies it, and so does exosim's `simulation:` reader (to locate each
/// value in the file).
struct OptionBound {
  const char* key;
  double SimulationOptions::*member;
  double lo;
  bool lo_included;
  double hi;
  const char* unit;    ///< "[s]" or ""
  bool after_t_start;  ///< the lower bound is t_start, not lo (t_end)

  double lower(const SimulationOptions& o) const { return after_t_start ? o.t_start : lo; }
  bool admits(double v, const SimulationOptions& o) const {
    const double l = lower(o);
    return std::isfinite(v) && (lo_included ? v >= l : v > l) && v < hi;
  }
  /// "must be > 0 [s]", "must be >= 0", "must be in [0, 1)".
  std::string requirement(const SimulationOptions& o) const {
    const std::string l = numberText(lower(o));
    std::string r = hi < std::numeric_limits<double>::infinity()
                        ? "in " + std::string(lo_included ? "[" : "(") + l + ", " + numberText(hi) + ")"
                        : (lo_included ? ">= " : "> ") + l;
    return "must be " + r + (*unit ? std::string(" ") + unit : "");
  }
};

/// The ranges of the numeric options (docs/simulation.md §5, docs/config.md "simulation").
inline const std::vector<OptionBound>& optionBounds() {
  constexpr double inf = std::numeric_limits<double>::infinity();
  static const std::vector<OptionBound> bounds = {
      {"t_end", &SimulationOptions::t_end, 0.0, false, inf, "[s]", true},
      {"dt_out", &SimulationOptions::dt_out, 0.0, false, inf, "[s]", false},
      {"rtol", &SimulationOptions::rtol, 0.0, false, inf, "", false},
      {"atol", &SimulationOptions::atol, 0.0, false, inf, "", false},
      {"max_step", &SimulationOptions::max_step, 0.0, true, inf, "[s]", false},
      {"cos_psi_margin", &SimulationOptions::cos_psi_margin, 0.0, true, 1.0, "", false},
      {"length_margin", &SimulationOptions::length_margin, 0.0, true, 1.0, "", false},
  };
  return bounds;
}

/// The bound of the option `key` (one of optionBounds()); nullptr if it has none.
inline const OptionBound* optionBound(const std::string& key) {
  for (const OptionBound& b : optionBounds())
    if (key == b.key) return &b;
  return nullptr;
}

/// Whether `o` can be run for a state of `nstate` components: "" if so, else what is wrong
/// ("dt_out must be > 0 [s], found 0"). The Simulator reports it as BAD_INPUT.
inline std::string checkOptions(const SimulationOptions& o, int nstate) {
  for (const OptionBound& b : optionBounds()) {
    const double v = o.*b.member;
    if (!b.admits(v, o)) return std::string(b.key) + " " + b.requirement(o) + ", found " + numberText(v);
  }
  const double samples = (o.t_end - o.t_start) / o.dt_out;
  if (!(samples <= kMaxOutputSamples))
    return "(t_end - t_start) / dt_out = " + numberText(samples) + " output samples, more than 1e15";
  if (!o.atol_vector.empty() && static_cast<int>(o.atol_vector.size()) != nstate)
    return "atol: expected " + std::to_string(nstate) + " entries (one per state component)";
  const OptionBound& atol = *optionBound("atol");
  for (double a : o.atol_vector)
    if (!atol.admits(a, o)) return "atol: every entry " + atol.requirement(o) + ", found " + numberText(a);
  if (!(o.max_steps > 0)) return "max_steps must be > 0";
  if (!erkOrderValid(o.order)) return "order must be 5 or 8, found " + std::to_string(o.order);
  return "";
}

/// The method's name in configs and summaries: "bdf", "adams", "erk", "auto".
inline const char* integrationMethodName(SimulationOptions::Method m) {
  switch (m) {
    case SimulationOptions::Method::BDF: return "bdf";
    case SimulationOptions::Method::Adams: return "adams";
    case SimulationOptions::Method::ERK: return "erk";
    default: return "auto";
  }
}

/// The method of a name of integrationMethodName ("bdf", "adams", "erk", "auto"); false
/// (and `*m` untouched) for any other name. exosim's `method:` key and Python's
/// SimulationOptions.method both read names through it.
inline bool integrationMethodFromName(const std::string& name, SimulationOptions::Method* m) {
  for (SimulationOptions::Method c : {SimulationOptions::Method::BDF, SimulationOptions::Method::Adams,
                                      SimulationOptions::Method::ERK, SimulationOptions::Method::Auto})
    if (name == integrationMethodName(c)) {
      *m = c;
      return true;
    }
  return false;
}

/// The linear solver's name in configs and summaries: "dense", "krylov", "auto".
inline const char* linearSolverName(SimulationOptions::LinearSolver s) {
  switch (s) {
    case SimulationOptions::LinearSolver::Dense: return "dense";
    case SimulationOptions::LinearSolver::Krylov: return "krylov";
    default: return "auto";
  }
}

/// The linear solver of a name of linearSolverName; false (and `*s` untouched) for any other
/// name. exosim's `linear_solver:` key and Python's SimulationOptions read names through it.
inline bool linearSolverFromName(const std::string& name, SimulationOptions::LinearSolver* s) {
  for (SimulationOptions::LinearSolver c : {SimulationOptions::LinearSolver::Dense, SimulationOptions::LinearSolver::Krylov,
                                            SimulationOptions::LinearSolver::Auto})
    if (name == linearSolverName(c)) {
      *s = c;
      return true;
    }
  return false;
}

/// `linear_solver: auto`'s threshold (docs/simulation.md §5.4, measured on chains): Krylov
/// from this many state components (2 per angle, 2 per elastic length) up, dense below.
constexpr int kAutoKrylovStates = 60;

/// What `linear_solver: auto` runs for a state of `nstate` components; any other choice is
/// returned as it is.
inline SimulationOptions::LinearSolver chooseLinearSolver(const SimulationOptions& o, int nstate) {
  if (o.linear_solver != SimulationOptions::LinearSolver::Auto) return o.linear_solver;
  return nstate >= kAutoKrylovStates ? SimulationOptions::LinearSolver::Krylov : SimulationOptions::LinearSolver::Dense;
}

/// `method: auto`'s thresholds (docs/simulation.md §5.2, measured): an axial mode faster
/// than kAutoStiffOmega [rad/s] makes a run stiff, unless rtol is below kAutoTightRtol.
constexpr double kAutoStiffOmega = 20.0;
constexpr double kAutoTightRtol = 1e-9;

/// What `method: auto` runs (docs/simulation.md §5.2): BDF when the fastest axial natural
/// frequency ω_max = max_i sqrt(k_i / M_ll,i(q0)) over the elastic links (as exosim validate
/// reports it; 0 without springs) exceeds kAutoStiffOmega and rtol >= kAutoTightRtol, Adams
/// otherwise (rigid or soft links, or tight tolerances: there CVODE's variable-order Adams
/// took the least CPU time of all methods, ARKODE's ERK included). Any other method is
/// returned as it is.
inline SimulationOptions::Method chooseMethod(const SimulationOptions& o, double omega_max) {
  if (o.method != SimulationOptions::Method::Auto) return o.method;
  return omega_max > kAutoStiffOmega && o.rtol >= kAutoTightRtol ? SimulationOptions::Method::BDF
                                                                 : SimulationOptions::Method::Adams;
}

/// The free coordinates of a model under `inputs` (one per link), as indices into q in state
/// order (docs/simulation.md §1): every angle φ_1..φ_n, ψ_1..ψ_n, then the length l_i of
/// each elastic link. A prescribed length is a function of time, a rigid one constant: not
/// part of the state.
template <typename Model>
std::vector<int> freeCoordinates(const Model& model, const std::vector<LinkInputs>& inputs) {
  std::vector<int> free;
  const int n = model.nlinks();
  for (int i = 0; i < n; ++i) free.push_back(model.idxPhi(i));
  for (int i = 0; i < n; ++i) free.push_back(model.idxPsi(i));
  for (int i = 0; i < n && i < static_cast<int>(inputs.size()); ++i)
    if (!lengthImposed(inputs[static_cast<std::size_t>(i)].length_mode))
      free.push_back(model.idxLength(i));
  return free;
}

/// The names of the state components, in state order: phi_1.., psi_1.., l_i of the elastic
/// links, then the same d-prefixed (used in messages and for a per-component atol).
template <typename Model>
std::vector<std::string> stateNames(const Model& model, const std::vector<LinkInputs>& inputs) {
  return exodyn::stateNames(model.nlinks(), freeCoordinates(model, inputs));
}

/// CVODE's counters at the end of a run (docs/simulation.md §5).
struct SimulationStats {
  long steps = 0, rhs_evals = 0, jac_evals = 0, lin_rhs_evals = 0, err_test_fails = 0,
       nonlin_iters = 0, nonlin_conv_fails = 0, root_evals = 0;
  /// Right-hand sides evaluated by exodyn itself: at output samples, and at the quadrature
  /// nodes of the work integrals when prescribed lengths need their forces (docs/simulation.md §3.2).
  long output_evals = 0;
  /// BDF with the Krylov solver (docs/simulation.md §5.4): GMRES iterations, preconditioner
  /// setups and solves, Jacobian-vector products (each one right-hand side, counted in
  /// lin_rhs_evals).
  long lin_iters = 0, prec_evals = 0, prec_solves = 0, jtimes_evals = 0;
  /// The method that ran (method: auto resolved, docs/simulation.md §5).
  SimulationOptions::Method method = SimulationOptions::Method::BDF;
  /// BDF's linear solver that ran (linear_solver: auto resolved); Dense for Adams and ERK.
  SimulationOptions::LinearSolver linear_solver = SimulationOptions::LinearSolver::Dense;
};

/// Work of one actuator over the run, split by sign: the negative part is what recuperation
/// could recover.
struct ActuatorWork {
  std::string name;
  double positive = 0.0, negative = 0.0;
};

enum class SimulationStatus {
  Completed,  ///< reached t_end
  Singular,   ///< stopped at a coordinate singularity (cos ψ → 0 or l → 0)
  Failed,     ///< CVODE failed, a non-finite value appeared, or the step budget ran out
  Stopped,    ///< the sample callback asked to stop
};

struct SimulationResult {
  SimulationStatus status = SimulationStatus::Completed;
  std::string message;    ///< empty on success
  std::string flag_name;  ///< CVODE's flag (CV_CONV_FAILURE, …) or exodyn's (NON_FINITE, SINGULAR, …)
  double t_final = 0.0;
  SimulationStats stats;
  std::vector<ActuatorWork> work;
  double work_in = 0.0;     ///< W_in(t_final): work of all inputs
  double dissipated = 0.0;  ///< D(t_final): energy dissipated by the dampers
  double max_energy_residual = 0.0;  ///< max over samples of |E − E0 − W_in + D|
  double wall_time = 0.0;   ///< [s]
  double cpu_time = 0.0;    ///< [s] of the process's CPU during run() (std::clock)
  bool ok() const { return status == SimulationStatus::Completed; }
};

}  // namespace sim
}  // namespace exodyn
