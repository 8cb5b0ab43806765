// exodyn — time integration with SUNDIALS 6: CVODE (BDF, Adams) or ARKODE's explicit
// Runge–Kutta (docs/simulation.md). Target exodyn::sim.
#pragma once

#include <Eigen/Core>

#include <algorithm>
#include <chrono>
#include <csignal>
#include <cmath>
#include <cstdlib>
#include <ctime>
#include <functional>
#include <limits>
#include <memory>
#include <sstream>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "exodyn/kinematics.hpp"
#include "exodyn/names.hpp"
#include "exodyn/sim/integrators.hpp"
#include "exodyn/sim/kernels.hpp"
#include "exodyn/sim/krylov.hpp"
#include "exodyn/sim/options.hpp"
#include "exodyn/sim/system.hpp"

namespace exodyn {
namespace sim {

/// What the sample callback sees. The system holds the full q, q̇, q̈, Q and the kinematics
/// (distal positions in system.data().distal) at time t.
struct SimulationSample {
  double t;
  SimulationSystem& system;
  double T, V, E, work_in, dissipated;
};

/// Optional hooks into Simulator::run (minimal, for the forward sensitivities of
/// sensitivity.hpp; docs/simulation.md §8). Each is called by the run at the point named.
struct RunHooks {
  virtual ~RunHooks() = default;
  /// After the integrator's setup, before the first step: "" or why the run cannot go on.
  virtual std::string attach(detail::Integrator& integ, SUNContext ctx, N_Vector y) = 0;
  /// At each node of the work quadrature (integrateWork), after powersAt(t): weight w.
  virtual void workNode(double t, double w) = 0;
  /// Before a sample's callback, the system evaluated at t.
  virtual void sample(double t) = 0;
};

namespace detail {
inline std::string num(double v) {
  std::ostringstream s;
  s.precision(6);
  s << v;
  return s.str();
}
}  // namespace detail

/// Integrates a SimulationSystem with CVODE (BDF + dense Newton, or Adams + fixed point) or
/// ARKODE's ERKStep (explicit Runge–Kutta), per SimulationOptions::method.
/// Sundials objects live for one run() and are released by RAII whatever happens.
class Simulator {
 public:
  using SampleCallback = std::function<bool(const SimulationSample&)>;

  Simulator(const Model& model, std::vector<LinkInputs> inputs, SimulationOptions options)
      : Simulator(model, std::move(inputs), Joints(), {}, std::move(options)) {}
  /// With the links' joints (empty: the defaults) and external forces (SimulationSystem).
  Simulator(const Model& model, std::vector<LinkInputs> inputs, Joints joints,
            std::vector<ExternalForce> external, SimulationOptions options)
      : sys_(model, std::move(inputs), std::move(joints), std::move(external)),
        opt_(std::move(options)),
        names_(exodyn::stateNames(sys_.model().nlinks(), sys_.freeCoordinates())) {}

  SimulationSystem& system() { return sys_; }
  const SimulationOptions& options() const { return opt_; }
  /// Hooks of the next runs (nullptr: none); not owned.
  void setHooks(RunHooks* hooks) { hooks_ = hooks; }
  RunHooks* hooks() const { return hooks_; }
  /// Names of the state components: phi_1.., psi_1.., l_i of elastic links, then d-prefixed rates.
  const std::vector<std::string>& stateNames() const { return names_; }

  /// Integrates from (q0, q̇0) (full coordinates; prescribed lengths are taken from their
  /// Δl(t_start) instead). Calls on_sample at t_start, t_start + dt_out, …, t_end and at the
  /// time of a failure or singularity (the last good state); returning false stops the run.
  SimulationResult run(const Eigen::VectorXd& q0, const Eigen::VectorXd& qd0,
                       const SampleCallback& on_sample) {
    const auto wall0 = std::chrono::steady_clock::now();
    const std::clock_t cpu0 = std::clock();
    SimulationResult res;
    res.t_final = opt_.t_start;
    for (const Actuator& a : sys_.actuators()) res.work.push_back({a.name, 0.0, 0.0});
    auto finish = [&](SimulationResult& r) -> SimulationResult {
      r.wall_time = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
      r.cpu_time = static_cast<double>(std::clock() - cpu0) / CLOCKS_PER_SEC;
      return r;
    };
    const std::string bad = checkInput(q0, qd0);
    if (!bad.empty()) {
      res.status = SimulationStatus::Failed;
      res.flag_name = "BAD_INPUT";
      res.message = bad;
      return finish(res);
    }

    const int ns = sys_.nstate();
    SUNContext ctx_raw = nullptr;
    if (SUNContext_Create(nullptr, &ctx_raw) != 0) return fail(res, "SUNContext_Create failed", finish);
    detail::SunPtr<SUNContext> ctx(ctx_raw);
    detail::SunPtr<N_Vector> y(N_VNew_Serial(ns, ctx.get())), ytmp(N_VNew_Serial(ns, ctx.get())),
        ewt(N_VNew_Serial(ns, ctx.get())), ele(N_VNew_Serial(ns, ctx.get()));
    if (!y || !ytmp || !ewt || !ele) return fail(res, "N_VNew_Serial failed", finish);
    // exodyn's compiled vector kernels (kernels.hpp, docs/simulation.md §5.1); CVODE's
    // internal vectors are cloned from y and inherit them.
    for (N_Vector v : {y.get(), ytmp.get(), ewt.get(), ele.get()}) detail::useCompiledKernels(v);
    double* yv = N_VGetArrayPointer(y.get());
    {
      Eigen::VectorXd q = q0, qd = qd0;
      sys_.packState(q, qd, yv);
    }
    // The initial state must be regular and away from the chart's singularities.
    std::vector<double> rw(static_cast<std::size_t>(ns));
    if (!sys_.rhs(opt_.t_start, yv, rw.data()) || !allFinite(rw.data(), ns)) {
      res.status = SimulationStatus::Failed;
      res.flag_name = "BAD_INITIAL_STATE";
      res.message = allFinite(rw.data(), ns)
                        ? "the mass matrix is not positive definite at the initial state: " +
                              singularityReport(opt_.t_start)
                        : "the initial state gives " + describeNonFinite(opt_.t_start, yv, rw.data());
      return finish(res);
    }
    const std::string sing = singularityCheck(opt_.t_start);
    if (!sing.empty()) {
      res.status = SimulationStatus::Singular;
      res.flag_name = "SINGULAR";
      res.message = sing;
      return finish(res);
    }

    res.stats.method = chooseMethod(opt_, opt_.method == SimulationOptions::Method::Auto ? fastestAxialOmega() : 0.0);
    detail::Integrator integ(res.stats.method);
    {
      const detail::KrylovHooks* krylov = useKrylov(res.stats);
      const std::string err =
          integ.setup(opt_, &Simulator::rhsFn, &Simulator::errHandler, this, y.get(), ctx.get(), krylov);
      if (!err.empty()) return fail(res, err + " " + last_error_, finish);
    }
    if (hooks_) {
      const std::string err = hooks_->attach(integ, ctx.get(), y.get());
      if (!err.empty()) return fail(res, err, finish);
    }
    integ_ = &integ;

    // Energies and the first sample.
    const double E0 = sampleEnergy(opt_.t_start, yv);
    double work = 0.0, diss = 0.0;
    long k_out = 0;
    bool stop = !emit(on_sample, opt_.t_start, work, diss, E0, res);
    double t = opt_.t_start;
    long steps = 0;
    // ERK: every output time is a stop time, so that samples are step ends (ARKODE's
    // interpolant is of degree 5 at most, below the order of its higher-order tables).
    const bool stop_at_outputs = integ.erk();
    double tstop = opt_.t_end;
    while (!stop && t < opt_.t_end) {
      if (opt_.stop_flag && *opt_.stop_flag != 0) {
        stop = true;
        break;
      }
      if (steps >= opt_.max_steps) {
        res.status = SimulationStatus::Failed;
        res.flag_name = "CV_TOO_MUCH_WORK";
        res.message = "the step budget (max_steps = " + std::to_string(opt_.max_steps) +
                      ") ran out at t = " + detail::num(t) + " s";
        emitLastGood(ytmp.get(), on_sample, t, work, diss, E0, res);
        break;
      }
      if (stop_at_outputs && k_out < lastOutput() && outputTime(k_out + 1) != tstop) {
        tstop = outputTime(k_out + 1);
        integ.setStopTime(tstop);
      }
      double tret = t;
      nan_report_.clear();
      int flag = integ.step(opt_.t_end, y.get(), &tret);
      ++steps;
      if (flag < 0) {
        res.status = SimulationStatus::Failed;
        res.flag_name = integ.flagName(flag);
        std::ostringstream m;
        m << integ.name() << " failed at t = " << detail::num(t) << " s with " << res.flag_name << " ("
          << detail::flagMeaning(flag) << ")";
        if (!nan_report_.empty()) m << ": " << nan_report_;
        else m << worstComponents(ewt.get(), ele.get());
        res.message = m.str();
        emitLastGood(ytmp.get(), on_sample, t, work, diss, E0, res);
        break;
      }
      // The singularity margins (docs/simulation.md §4) at the step's end; if one is crossed,
      // the crossing time along the step's interpolant ends the run there.
      ++res.stats.root_evals;
      double tend = tret;
      const bool singular = !regular(tret, yv);
      if (singular) tend = crossing(t, tret, ytmp.get());
      // Work integrals and samples over (t, tend], split at each output time.
      double a = t;
      for (;;) {
        const double t_next = outputTime(k_out + 1);
        const bool is_output = k_out < lastOutput() &&
                               (t_next <= tend + 1e-12 * opt_.dt_out ||
                                (!singular && flag == CV_TSTOP_RETURN && tend >= opt_.t_end));
        const double b = is_output ? std::min(t_next, tend) : tend;
        integrateWork(ytmp.get(), a, b, work, diss, res);
        a = b;
        if (!is_output) break;
        ++k_out;
        const double* ys = yv;
        if (b != tret) {
          integ.dky(b, ytmp.get());
          ys = N_VGetArrayPointer(ytmp.get());
        }
        if (!emit(on_sample, b, work, diss, E0, res, ys)) {
          stop = true;
          break;
        }
      }
      t = tend;
      if (singular && !stop) {
        res.status = SimulationStatus::Singular;
        res.flag_name = "SINGULAR";
        integ.dky(t, ytmp.get());
        const double* ys = N_VGetArrayPointer(ytmp.get());
        sys_.expand(t, ys);
        res.message = singularityReport(t);
        if (t > res.t_final) emit(on_sample, t, work, diss, E0, res, ys);
        break;
      }
    }
    if (stop && res.status == SimulationStatus::Completed) {
      res.status = SimulationStatus::Stopped;
      res.flag_name = "STOPPED";
      res.message = "stopped at t = " + detail::num(t) + " s";
    }
    res.t_final = t;
    res.work_in = work;
    res.dissipated = diss;
    integ.collectStats(res.stats);
    integ_ = nullptr;
    prec_.reset();
    return finish(res);
  }

 private:
  template <typename F>
  SimulationResult fail(SimulationResult& res, const std::string& what, F& finish) {
    res.status = SimulationStatus::Failed;
    res.flag_name = "SETUP";
    res.message = what;
    return finish(res);
  }

  /// BDF's linear solver (docs/simulation.md §5.4), resolved into stats.linear_solver: for
  /// Krylov, a new preconditioner and the callbacks that reach it; nullptr for dense.
  const detail::KrylovHooks* useKrylov(SimulationStats& stats) {
    using LS = SimulationOptions::LinearSolver;
    stats.linear_solver = stats.method == SimulationOptions::Method::BDF ? chooseLinearSolver(opt_, sys_.nstate()) : LS::Dense;
    if (stats.linear_solver != LS::Krylov) return nullptr;
    prec_ = std::make_unique<AxialPreconditioner>(sys_);
    static const detail::KrylovHooks hooks{&Simulator::precSetupFn, &Simulator::precSolveFn};
    return &hooks;
  }
  static int precSetupFn(double t, N_Vector y, N_Vector, sunbooleantype, sunbooleantype* jcur, double gamma, void* user) {
    *jcur = SUNTRUE;  // the frames are recomputed at every setup (O(n))
    return static_cast<Simulator*>(user)->prec_->setup(t, N_VGetArrayPointer(y), gamma) ? 0 : 1;
  }
  static int precSolveFn(double, N_Vector, N_Vector, N_Vector r, N_Vector z, double gamma, double, int, void* user) {
    return static_cast<Simulator*>(user)->prec_->solve(N_VGetArrayPointer(r), N_VGetArrayPointer(z), gamma) ? 0 : 1;
  }

  /// The initial state and the options (sim::checkOptions): "" if they can be run.
  std::string checkInput(const Eigen::VectorXd& q0, const Eigen::VectorXd& qd0) const {
    const int nq = sys_.model().nq();
    if (q0.size() != nq || qd0.size() != nq) return "q0 and qd0 must have 3n = " + std::to_string(nq) + " entries";
    if (!q0.allFinite() || !qd0.allFinite()) return "the initial state has non-finite values";
    return sim::checkOptions(opt_, sys_.nstate());
  }

  /// Output times t_start + k dt_out, the last one clipped to t_end (k = 0..lastOutput()).
  long lastOutput() const {
    return static_cast<long>(std::ceil((opt_.t_end - opt_.t_start) / opt_.dt_out - 1e-9));
  }
  double outputTime(long k) const {
    return k >= lastOutput() ? opt_.t_end : opt_.t_start + static_cast<double>(k) * opt_.dt_out;
  }

  static bool allFinite(const double* v, int n) {
    for (int k = 0; k < n; ++k)
      if (!std::isfinite(v[k])) return false;
    return true;
  }

  std::string linkLabel(int i) const { return exodyn::linkLabel(i, sys_.model().link(i).name); }

  /// The singularity margins (docs/simulation.md §4): min over links of cos²ψ_i − margin²
  /// and l_i − margin·l0_i (> 0: regular). Leaves the full q of (t, y) in the system.
  double margin(double t, const double* y) {
    sys_.expand(t, y);
    const Model& m = sys_.model();
    const double c2 = opt_.cos_psi_margin * opt_.cos_psi_margin;
    double g = std::numeric_limits<double>::infinity();
    for (int i = 0; i < m.nlinks(); ++i) {
      const double c = std::cos(sys_.q()[m.idxPsi(i)]);
      g = std::min(g, c * c - c2);
      g = std::min(g, sys_.q()[m.idxLength(i)] - opt_.length_margin * m.link(i).rest_length);
    }
    return g;
  }
  bool regular(double t, const double* y) { return margin(t, y) > 0; }

  /// The first time in (a, b] at which a margin is crossed, b's margin being crossed: by
  /// bisection along the last step's interpolant, to 1e-13 of the step (what CVODE's root
  /// finder did before, docs/simulation.md §4). Returns the end of the bracket, on or past
  /// the margin.
  double crossing(double a, double b, N_Vector ytmp) {
    const double tol = 1e-13 * std::max(std::abs(b - a), std::abs(b) * 1e-3);
    for (int it = 0; it < 200 && b - a > tol; ++it) {
      const double mid = 0.5 * (a + b);
      integ_->dky(mid, ytmp);
      if (regular(mid, N_VGetArrayPointer(ytmp))) a = mid;
      else b = mid;
    }
    return b;
  }

  std::string singularityCheck(double t) {
    std::vector<double> y(static_cast<std::size_t>(sys_.nstate()));
    sys_.packState(sys_.q(), sys_.qd(), y.data());
    return regular(t, y.data()) ? "" : singularityReport(t);
  }

  /// ω_max = max sqrt(k_i / M_ll,i) over the elastic links with springs at the state in the
  /// system (the initial one), as exosim validate reports it; 0 without springs.
  double fastestAxialOmega() {
    const Model& m = sys_.model();
    double w = 0.0;
    bool any = false;
    for (int i = 0; i < m.nlinks(); ++i)
      if (!sys_.prescribed(i) && m.link(i).stiffness > 0) any = true;
    if (!any) return 0.0;
    // M's diagonal by M3 in O(n), as exosim eval computes it (no dense M for long chains).
    computeFrames(m, sys_.data(), sys_.q());
    for (int i = 0; i < m.nlinks(); ++i) {
      if (sys_.prescribed(i) || !(m.link(i).stiffness > 0)) continue;
      const double M = rules::massDiagonal(m.muDiag(i), m.link(i).inertia, sys_.data().length[i],
                                           sys_.data().cos_psi[i]).length;  // M3
      w = std::max(w, M > 0 ? std::sqrt(m.link(i).stiffness / M) : std::numeric_limits<double>::infinity());
    }
    return w;
  }

  std::string singularityReport(double t) const {
    const Model& m = sys_.model();
    std::ostringstream s;
    bool any = false;
    for (int i = 0; i < m.nlinks(); ++i) {
      const double psi = sys_.q()[m.idxPsi(i)], l = sys_.q()[m.idxLength(i)];
      if (!(std::abs(std::cos(psi)) > opt_.cos_psi_margin * (1 + 1e-6))) {
        s << (any ? "; " : "") << linkLabel(i) << " reached |cos psi| = " << detail::num(std::abs(std::cos(psi)))
          << " (psi = " << detail::num(psi) << " rad) at t = " << detail::num(t)
          << " s: the link is along the angle chart's pole (the model's z axis), where phi, psi are"
             " singular; turn the chart so that typical poses keep away from psi = +-pi/2 (exosim:"
             " chart: {pole: -y, azimuth_zero: -z} for legs hanging down a z-up world; docs/simulation.md 4)";
        any = true;
      }
      if (!(l > opt_.length_margin * m.link(i).rest_length * (1 + 1e-6))) {
        s << (any ? "; " : "") << linkLabel(i) << " length fell to " << detail::num(l) << " m (< "
          << opt_.length_margin << " l0) at t = " << detail::num(t) << " s";
        any = true;
      }
    }
    return any ? s.str() : "no coordinate singularity found";
  }

  double sampleEnergy(double t, const double* y) {
    std::vector<double> yd(static_cast<std::size_t>(sys_.nstate()));
    sys_.rhs(t, y, yd.data());
    return sys_.kinetic() + sys_.potential();
  }

  /// After a failure at t (the end of the last successful step): the last good state as
  /// the final sample, unless it was just emitted as an output sample (docs/simulation.md §6).
  void emitLastGood(N_Vector ytmp, const SampleCallback& cb, double t, double work,
                    double diss, double E0, SimulationResult& res) {
    if (!(t > res.t_final)) return;  // res.t_final: the time of the last sample emitted
    if (integ_->dky(t, ytmp) != 0) return;
    const double* y = N_VGetArrayPointer(ytmp);
    for (int k = 0; k < sys_.nstate(); ++k)
      if (!std::isfinite(y[k])) return;
    emit(cb, t, work, diss, E0, res, y);
  }

  /// Evaluates the system at (t, y) (y = nullptr: as left by the last rhs), calls back.
  bool emit(const SampleCallback& cb, double t, double work, double diss, double E0,
            SimulationResult& res, const double* y = nullptr) {
    if (y) {
      std::vector<double>& yd = scratch_;
      yd.resize(static_cast<std::size_t>(sys_.nstate()));
      sys_.rhs(t, y, yd.data());
      ++res.stats.output_evals;
    }
    sys_.actuatorOutputs();
    forwardKinematics(sys_.model(), sys_.data(), sys_.q(), sys_.qd());
    const double T = sys_.kinetic(), V = sys_.potential(), E = T + V;
    res.max_energy_residual = std::max(res.max_energy_residual, std::abs(E - E0 - work + diss));
    res.t_final = t;
    if (hooks_) hooks_->sample(t);
    if (!cb) return true;
    SimulationSample s{t, sys_, T, V, E, work, diss};
    return cb(s);
  }

  /// Gauss–Legendre (3 points) of the input powers and the dissipation over [a, b] along
  /// CVODE's interpolant of the last step.
  void integrateWork(N_Vector ytmp, double a, double b, double& work, double& diss,
                     SimulationResult& res) {
    if (!(b > a) || !sys_.hasWork()) return;
    static const double x[3] = {-0.7745966692414834, 0.0, 0.7745966692414834};
    static const double w[3] = {5.0 / 9.0, 8.0 / 9.0, 5.0 / 9.0};
    const double half = 0.5 * (b - a), mid = 0.5 * (a + b);
    scratch_.resize(static_cast<std::size_t>(sys_.nstate()));
    for (int k = 0; k < 3; ++k) {
      const double tk = mid + half * x[k];
      integ_->dky(tk, ytmp);
      sys_.powersAt(tk, N_VGetArrayPointer(ytmp), scratch_.data());
      if (sys_.powersNeedRhs()) ++res.stats.output_evals;
      const auto& P = sys_.actuatorPowers();
      for (Eigen::Index j = 0; j < P.size(); ++j) {
        const double e = half * w[k] * P[j];
        (e > 0 ? res.work[static_cast<std::size_t>(j)].positive : res.work[static_cast<std::size_t>(j)].negative) += e;
        work += e;
      }
      diss += half * w[k] * sys_.dissipation();
      if (hooks_) hooks_->workNode(tk, half * w[k]);
    }
  }

  std::string worstComponents(N_Vector ewt, N_Vector ele) const {
    if (!integ_->errWeightsAndLocalErrors(ewt, ele)) return "";
    const double* w = N_VGetArrayPointer(ewt);
    const double* e = N_VGetArrayPointer(ele);
    std::vector<std::pair<double, int>> v;
    for (int k = 0; k < sys_.nstate(); ++k) v.push_back({std::abs(w[k] * e[k]), k});
    std::sort(v.begin(), v.end(), [](auto& p, auto& q) { return p.first > q.first; });
    std::ostringstream s;
    s << "; largest weighted local errors:";
    for (std::size_t k = 0; k < std::min<std::size_t>(3, v.size()); ++k)
      s << (k ? "," : "") << " " << names_[static_cast<std::size_t>(v[k].second)] << " (" << detail::num(v[k].first) << ")";
    if (!last_error_.empty()) s << "; " << integ_->name() << ": " << last_error_;
    return s.str();
  }

  std::string describeNonFinite(double t, const double* y, const double* ydot) const {
    std::ostringstream s;
    s << "non-finite value at t = " << detail::num(t) << " s in";
    int shown = 0;
    for (int k = 0; k < sys_.nstate() && shown < 4; ++k) {
      const std::string& nm = names_[static_cast<std::size_t>(k)];
      if (!std::isfinite(y[k])) {
        s << " " << nm << " = " << y[k];
        ++shown;
      } else if (ydot && !std::isfinite(ydot[k])) {
        s << " d/dt " << nm << " = " << ydot[k];
        ++shown;
      }
    }
    return s.str();
  }

  static int rhsFn(double t, N_Vector y, N_Vector ydot, void* user) {
    auto* self = static_cast<Simulator*>(user);
    const double* yv = N_VGetArrayPointer(y);
    double* yd = N_VGetArrayPointer(ydot);
    const int ns = self->sys_.nstate();
    if (!allFinite(yv, ns)) {
      self->nan_report_ = self->describeNonFinite(t, yv, nullptr);
      return -1;  // unrecoverable: a NaN never goes away by reducing the step
    }
    if (!self->sys_.rhs(t, yv, yd)) return 1;  // M not positive definite: try a smaller step
    if (!allFinite(yd, ns)) {
      self->nan_report_ = self->describeNonFinite(t, yv, yd);
      return -1;
    }
    return 0;
  }

  static void errHandler(int, const char* module, const char* function, char* msg, void* user) {
    auto* self = static_cast<Simulator*>(user);
    self->last_error_ = std::string(module ? module : "") + "/" + (function ? function : "") + ": " + (msg ? msg : "");
  }

  SimulationSystem sys_;
  SimulationOptions opt_;
  std::vector<std::string> names_;
  std::vector<double> scratch_;
  std::string nan_report_, last_error_;
  detail::Integrator* integ_ = nullptr;  ///< during run()
  RunHooks* hooks_ = nullptr;
  std::unique_ptr<AxialPreconditioner> prec_;  ///< during run(), BDF with the Krylov solver
};

}  // namespace sim
}  // namespace exodyn
