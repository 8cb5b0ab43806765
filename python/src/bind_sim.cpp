// exodyn's Python module: the simulator's inputs and options (inputs.hpp, sim/options.hpp),
// simulations of a model or of an exosim config, and batches on a thread pool. A config is
// loaded by exosim's own loader (exosim_core) and run by exosim run's own code
// (src/cli/run_core.hpp: makeSimulator, simulateRows, trajectoryColumns, summaryJson), so
// that every config, message, column and number is exosim's.
#include <nanobind/eigen/dense.h>
#include <nanobind/ndarray.h>
#include <nanobind/stl/optional.h>
#include <nanobind/stl/pair.h>
#include <nanobind/stl/shared_ptr.h>
#include <nanobind/stl/string.h>
#include <nanobind/stl/tuple.h>
#include <nanobind/stl/unique_ptr.h>
#include <nanobind/stl/vector.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <csignal>
#include <mutex>
#include <optional>
#include <exception>
#include <memory>
#include <sstream>
#include <string>
#include <thread>
#include <tuple>
#include <vector>

#include <exodyn/sim/simulator.hpp>

#include "common.hpp"
#include "config.hpp"
#include "config_args.hpp"
#include "eval.hpp"
#include "run_core.hpp"

namespace exodyn_py {

namespace {

using exodyn::LengthMode;
using exodyn::LinkInputs;
using exodyn::Signal;
using exodyn::Table;
using exodyn::Torque;
using exodyn::sim::SimulationOptions;

/// A loaded exosim config, with what it was loaded from (to load it again with overrides).
struct PyConfig {
  exosim::Config cfg;
  std::string text, source, base_dir;
  std::vector<std::string> overrides;
};

/// A simulation of a model built in Python: what exodyn::sim::Simulator takes; or, made by
/// Config.simulation_spec(), a config's (run by exosim run's makeSimulator, with the
/// config's joints, chart and external forces).
struct Simulation {
  exodyn::Model model;
  std::vector<LinkInputs> inputs;
  Eigen::VectorXd q0, qd0;
  SimulationOptions options;
  std::shared_ptr<const exosim::Config> config;
};

/// The outcome of one run: exosim's columns and rows (row-major), its result and summary.
struct RunOutput {
  std::vector<std::string> columns;
  std::vector<double> values;
  long rows = 0;
  exodyn::sim::SimulationResult result;
  std::string summary_json;
};

std::unique_ptr<RunOutput> runSimulator(exodyn::sim::Simulator& sim, const Eigen::VectorXd& q0,
                                        const Eigen::VectorXd& qd0) {
  auto out = std::make_unique<RunOutput>();
  out->columns = exosim::trajectoryColumns(sim.system());
  out->result = exosim::simulateRows(sim, q0, qd0, [&](const std::vector<double>& v, double) {
    out->values.insert(out->values.end(), v.begin(), v.end());
    ++out->rows;
    return true;
  });
  out->summary_json = exosim::summaryJson(out->result, out->rows);
  return out;
}

/// exosim run's path: the config's simulator (run_core.hpp's makeSimulator).
std::unique_ptr<RunOutput> runConfig(const exosim::Config& cfg, const volatile std::sig_atomic_t* stop) {
  exodyn::sim::Simulator sim = exosim::makeSimulator(cfg, stop);
  return runSimulator(sim, cfg.q, cfg.qd);
}

std::unique_ptr<RunOutput> runSimulation(const Simulation& s, const volatile std::sig_atomic_t* stop) {
  if (s.config) {
    exodyn::sim::Simulator sim = exosim::makeSimulator(*s.config, stop);
    return runSimulator(sim, s.q0, s.qd0);
  }
  SimulationOptions options = s.options;
  options.stop_flag = stop;
  exodyn::sim::Simulator sim(s.model, s.inputs, options);
  return runSimulator(sim, s.q0, s.qd0);
}

/// One item of a run: a config or a simulation (pointers into Python objects that the
/// caller keeps alive).
struct BatchItem {
  const PyConfig* config = nullptr;
  const Simulation* simulation = nullptr;
};

/// A KeyboardInterrupt (or another exception of a signal handler) caught while the runs
/// were going: raised again once the threads are done (the translator in bindSimulation).
struct Interrupted {
  PyObject *type, *value, *traceback;
};

/// Runs the items on `threads` C++ threads (at least one: also a single run), the GIL
/// released; the calling thread waits for them and checks for signals every 50 ms (Ctrl-C
/// stops every run within one solver step, through SimulationOptions::stop_flag, and
/// raises KeyboardInterrupt). Results in input order.
std::vector<std::unique_ptr<RunOutput>> runBatch(const std::vector<BatchItem>& items, int threads) {
  const std::size_t n = items.size();
  std::vector<std::unique_ptr<RunOutput>> out(n);
  std::vector<std::exception_ptr> errors(n);
  if (n == 0) return out;
  volatile std::sig_atomic_t stop = 0;
  std::atomic<std::size_t> next{0};
  std::mutex mutex;
  std::condition_variable finished;
  std::size_t running = 0;
  auto work = [&]() {
    for (std::size_t k; (k = next.fetch_add(1)) < n;) {
      try {
        out[k] = items[k].config ? runConfig(items[k].config->cfg, &stop) : runSimulation(*items[k].simulation, &stop);
      } catch (...) {
        errors[k] = std::current_exception();
      }
    }
    std::lock_guard<std::mutex> lock(mutex);
    --running;
    finished.notify_all();
  };
  if (threads <= 0) threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  const std::size_t nthreads = std::min<std::size_t>(static_cast<std::size_t>(threads), n);
  std::vector<std::thread> pool;
  running = nthreads;
  for (std::size_t t = 0; t < nthreads; ++t) pool.emplace_back(work);
  std::optional<Interrupted> interrupted;
  {
    std::unique_lock<std::mutex> lock(mutex);
    while (running > 0) {
      if (finished.wait_for(lock, std::chrono::milliseconds(50), [&] { return running == 0; })) break;
      if (interrupted) continue;
      lock.unlock();
      {
        nb::gil_scoped_acquire gil;
        if (PyErr_CheckSignals() != 0) {
          Interrupted i{};
          PyErr_Fetch(&i.type, &i.value, &i.traceback);
          interrupted = i;
          stop = 1;
        }
      }
      lock.lock();
    }
  }
  for (std::thread& t : pool) t.join();
  if (interrupted) throw *interrupted;
  for (std::size_t k = 0; k < n; ++k)
    if (errors[k]) {
      try {
        std::rethrow_exception(errors[k]);
      } catch (const std::exception& e) {
        throw nb::value_error((n == 1 ? std::string(e.what()) : "item " + std::to_string(k) + ": " + e.what()).c_str());
      }
    }
  return out;
}

const char* methodName(SimulationOptions::Method m) { return exodyn::sim::integrationMethodName(m); }
SimulationOptions::Method methodFrom(const std::string& s) {
  SimulationOptions::Method m = SimulationOptions::Method::BDF;
  if (exodyn::sim::integrationMethodFromName(s, &m)) return m;
  throw nb::value_error(("method must be 'bdf', 'adams', 'erk' or 'auto', found '" + s + "'").c_str());
}

SimulationOptions::LinearSolver linearSolverFrom(const std::string& s) {
  SimulationOptions::LinearSolver ls = SimulationOptions::LinearSolver::Auto;
  if (exodyn::sim::linearSolverFromName(s, &ls)) return ls;
  throw nb::value_error(("linear_solver must be 'dense', 'krylov' or 'auto', found '" + s + "'").c_str());
}

const char* signalKind(const Signal& s) {
  switch (s.kind) {
    case Signal::Kind::Constant: return "constant";
    case Signal::Kind::Sine: return "sine";
    case Signal::Kind::Table: return "table";
  }
  return "unknown";
}

std::string signalRepr(const Signal& s) {
  switch (s.kind) {
    case Signal::Kind::Constant: return "Signal.constant(" + exodyn::numberText(s.offset) + ")";
    case Signal::Kind::Sine:
      return "Signal.sine(offset=" + exodyn::numberText(s.offset) + ", amplitude=" + exodyn::numberText(s.amplitude) +
             ", omega=" + exodyn::numberText(s.omega) + ", phase=" + exodyn::numberText(s.phase) + ")";
    case Signal::Kind::Table: return "Signal.table(<" + std::to_string(s.table->times().size()) + " samples>)";
  }
  return "Signal()";
}

nb::dict statsDict(const exodyn::sim::SimulationStats& st) {
  nb::dict d;
  d["steps"] = st.steps;
  d["rhs_evals"] = st.rhs_evals;
  d["jac_evals"] = st.jac_evals;
  d["lin_rhs_evals"] = st.lin_rhs_evals;
  d["err_test_fails"] = st.err_test_fails;
  d["nonlin_iters"] = st.nonlin_iters;
  d["nonlin_conv_fails"] = st.nonlin_conv_fails;
  d["root_evals"] = st.root_evals;
  d["output_evals"] = st.output_evals;
  d["lin_iters"] = st.lin_iters;
  d["prec_evals"] = st.prec_evals;
  return d;
}

/// Diagnostics as (file, line, column, key_path, message, formatted) tuples, sorted as exosim prints them.
std::vector<std::tuple<std::string, int, int, std::string, std::string, std::string>> diagnosticTuples(
    const exosim::Diagnostics& diag) {
  std::vector<std::tuple<std::string, int, int, std::string, std::string, std::string>> out;
  for (const exosim::Diagnostic& d : diag.sorted()) {
    std::string file = d.file.empty() ? diag.source() : d.file;
    if (d.file.empty() && d.mark.origin > 0) file = exosim::overrideLabel(d.mark.origin);
    out.emplace_back(file, d.mark.line, d.mark.column, d.path, d.message,
                     exosim::formatDiagnostic(diag.source(), d));
  }
  return out;
}

}  // namespace

void bindSimulation(nb::module_& m) {
  // ---- signals (docs/simulation.md section 2) --------------------------------------------
  nb::class_<Table>(m, "Table",
                    "A sampled function of time, linear or cubic spline, optionally periodic; immutable.")
      .def(
          "__init__",
          [](Table* self, std::vector<double> t, std::vector<double> v, const std::string& interpolation,
             bool periodic) {
            Table::Interpolation interp;
            if (interpolation == "linear") interp = Table::Interpolation::Linear;
            else if (interpolation == "cubic") interp = Table::Interpolation::Cubic;
            else throw nb::value_error(("interpolation must be 'linear' or 'cubic', found '" + interpolation + "'").c_str());
            new (self) Table(std::move(t), std::move(v), interp, periodic);  // std::invalid_argument: ValueError
          },
          nb::arg("t"), nb::arg("v"), nb::arg("interpolation") = "linear", nb::arg("periodic") = false,
          "t strictly increasing (at least 2 samples); a periodic table ends on its first value.")
      .def_prop_ro("times", &Table::times)
      .def_prop_ro("values", &Table::values)
      .def_prop_ro("periodic", &Table::periodic)
      .def_prop_ro("interpolation", [](const Table& t) {
        return t.interpolation() == Table::Interpolation::Cubic ? "cubic" : "linear";
      })
      .def(
          "__call__",
          [](const Table& t, double time) {
            double v = 0, r = 0, a = 0;
            t.eval(time, v, r, a);
            return v;
          },
          nb::arg("t"), "The value at time t.");

  nb::class_<Signal>(m, "Signal",
                     "A scalar function of time: a constant, offset + amplitude sin(omega t + phase), or a "
                     "Table. A float converts to a constant.")
      .def(nb::init<>(), "The constant 0.")
      .def("__init__", [](Signal* self, double c) { new (self) Signal(Signal::constant(c)); }, nb::arg("value"),
           "The constant `value`.")
      .def_static("constant", &Signal::constant, nb::arg("value"))
      .def_static(
          "sine",
          [](double amplitude, double omega, double offset, double phase) {
            return Signal::sine(offset, amplitude, omega, phase);
          },
          nb::arg("amplitude"), nb::arg("omega"), nb::arg("offset") = 0.0, nb::arg("phase") = 0.0,
          "offset + amplitude sin(omega t + phase); omega [rad/s], phase [rad]")
      .def_static(
          "table", [](std::shared_ptr<const Table> t) { return Signal::fromTable(std::move(t)); }, nb::arg("table"))
      .def_prop_ro("kind", &signalKind, "'constant', 'sine' or 'table'")
      .def_ro("offset", &Signal::offset)
      .def_ro("amplitude", &Signal::amplitude)
      .def_ro("omega", &Signal::omega)
      .def_ro("phase", &Signal::phase)
      .def_prop_ro("table_data", [](const Signal& s) { return s.table; }, "the Table, or None")
      .def(
          "__call__", [](const Signal& s, double t) { return s.value(t); }, nb::arg("t"), "The value at time t.")
      .def(
          "eval",
          [](const Signal& s, double t) {
            double v = 0, r = 0, a = 0;
            s.eval(t, v, r, a);
            return std::make_tuple(v, r, a);
          },
          nb::arg("t"), "(value, rate, acceleration) at time t.")
      .def("__repr__", &signalRepr);
  nb::implicitly_convertible<double, Signal>();

  nb::class_<Torque>(m, "Torque",
                     "A generalized force on an angle: an open-loop Signal, or a PD motor "
                     "kp (ref(t) - angle) + kd (ref'(t) - rate). A Signal or a float converts to an open one.")
      .def(nb::init<>(), "No torque.")
      .def("__init__", [](Torque* self, const Signal& s) { new (self) Torque(Torque::open(s)); }, nb::arg("signal"),
           "The open-loop torque `signal`.")
      .def_static("open", &Torque::open, nb::arg("signal"))
      .def_static("pd", &Torque::pd, nb::arg("reference"), nb::arg("kp"), nb::arg("kd"),
                  "A PD motor tracking the reference angle [rad]: gains kp [N m/rad], kd [N m s/rad].")
      .def_prop_ro("kind", [](const Torque& t) { return t.kind == Torque::Kind::PD ? "pd" : "signal"; })
      .def_ro("signal", &Torque::signal, "the torque, or the PD motor's reference angle")
      .def_ro("kp", &Torque::kp)
      .def_ro("kd", &Torque::kd)
      .def("value", &Torque::value<double>, nb::arg("t"), nb::arg("angle"), nb::arg("rate"),
           "The torque at time t for the coordinate's angle and rate.");
  nb::implicitly_convertible<Signal, Torque>();
  nb::implicitly_convertible<double, Torque>();

  nb::enum_<LengthMode>(m, "LengthMode", "How a link's length evolves (docs/simulation.md section 2.1).")
      .value("ELASTIC", LengthMode::Elastic, "a degree of freedom with the spring, damper and axial_force")
      .value("PRESCRIBED", LengthMode::Prescribed, "l = l0 + delta_length(t), imposed")
      .value("RIGID", LengthMode::Rigid, "l = l0: no length coordinate, no spring (as PRESCRIBED with delta 0, faster)");

  const LinkInputs di;
  nb::class_<LinkInputs>(m, "LinkInputs", "Everything applied to one link during a simulation.")
      .def(
          "__init__",
          [](LinkInputs* self, Torque torque_phi, Torque torque_psi, LengthMode length_mode, Signal axial_force,
             Signal delta_length) {
            new (self) LinkInputs();
            self->torque_phi = std::move(torque_phi);
            self->torque_psi = std::move(torque_psi);
            self->length_mode = length_mode;
            self->axial_force = std::move(axial_force);
            self->delta_length = std::move(delta_length);
          },
          nb::kw_only(), nb::arg("torque_phi") = di.torque_phi, nb::arg("torque_psi") = di.torque_psi,
          nb::arg("length_mode") = di.length_mode, nb::arg("axial_force") = di.axial_force,
          nb::arg("delta_length") = di.delta_length)
      .def_rw("torque_phi", &LinkInputs::torque_phi, "M_phi [N m]")
      .def_rw("torque_psi", &LinkInputs::torque_psi, "M_psi [N m]")
      .def_rw("length_mode", &LinkInputs::length_mode)
      .def_rw("axial_force", &LinkInputs::axial_force, "F_l [N] (elastic links)")
      .def_rw("delta_length", &LinkInputs::delta_length, "delta l(t) [m] (prescribed links)");

  const SimulationOptions dopt;
  nb::class_<SimulationOptions>(m, "SimulationOptions",
                                "What a run is asked (docs/simulation.md section 5; exosim's simulation: block).")
      .def(
          "__init__",
          [](SimulationOptions* self, double t_start, double t_end, double dt_out, const std::string& method, int order,
             const std::string& linear_solver, double rtol, double atol, std::vector<double> atol_vector, double max_step, long max_steps,
             double cos_psi_margin, double length_margin) {
            new (self) SimulationOptions();
            self->t_start = t_start;
            self->t_end = t_end;
            self->dt_out = dt_out;
            self->method = methodFrom(method);
            if (!exodyn::sim::erkOrderValid(order))
              throw nb::value_error(("order must be 5 or 8, found " + std::to_string(order)).c_str());
            self->order = order;
            self->linear_solver = linearSolverFrom(linear_solver);
            self->rtol = rtol;
            self->atol = atol;
            self->atol_vector = std::move(atol_vector);
            self->max_step = max_step;
            self->max_steps = max_steps;
            self->cos_psi_margin = cos_psi_margin;
            self->length_margin = length_margin;
          },
          nb::kw_only(), nb::arg("t_start") = dopt.t_start, nb::arg("t_end") = dopt.t_end,
          nb::arg("dt_out") = dopt.dt_out, nb::arg("method") = methodName(dopt.method), nb::arg("order") = dopt.order,
          nb::arg("linear_solver") = exodyn::sim::linearSolverName(dopt.linear_solver), nb::arg("rtol") = dopt.rtol,
          nb::arg("atol") = dopt.atol, nb::arg("atol_vector") = dopt.atol_vector, nb::arg("max_step") = dopt.max_step,
          nb::arg("max_steps") = dopt.max_steps, nb::arg("cos_psi_margin") = dopt.cos_psi_margin,
          nb::arg("length_margin") = dopt.length_margin)
      .def_rw("t_start", &SimulationOptions::t_start, "[s]")
      .def_rw("t_end", &SimulationOptions::t_end, "[s]")
      .def_rw("dt_out", &SimulationOptions::dt_out, "output sample period [s]")
      .def_prop_rw(
          "method", [](const SimulationOptions& o) { return methodName(o.method); },
          [](SimulationOptions& o, const std::string& s) { o.method = methodFrom(s); },
          "'bdf', 'adams', 'erk' (ARKODE's explicit Runge-Kutta, of `order`) or 'auto' (docs/simulation.md section 5)")
      .def_prop_rw(
          "order", [](const SimulationOptions& o) { return o.order; },
          [](SimulationOptions& o, int k) {
            if (!exodyn::sim::erkOrderValid(k))
              throw nb::value_error(("order must be 5 or 8, found " + std::to_string(k)).c_str());
            o.order = k;
          },
          "method 'erk': 5 (Dormand-Prince 5(4)) or 8 (Fehlberg 8(7))")
      .def_prop_rw(
          "linear_solver", [](const SimulationOptions& o) { return exodyn::sim::linearSolverName(o.linear_solver); },
          [](SimulationOptions& o, const std::string& s) { o.linear_solver = linearSolverFrom(s); },
          "method 'bdf': 'dense', 'krylov' (matrix-free, O(n) a step) or 'auto' (docs/simulation.md section 5.4)")
      .def_rw("rtol", &SimulationOptions::rtol)
      .def_rw("atol", &SimulationOptions::atol, "scalar absolute tolerance")
      .def_rw("atol_vector", &SimulationOptions::atol_vector, "per state component; overrides atol if not empty")
      .def_rw("max_step", &SimulationOptions::max_step, "0: no limit [s]")
      .def_rw("max_steps", &SimulationOptions::max_steps, "step budget over the run")
      .def_rw("cos_psi_margin", &SimulationOptions::cos_psi_margin, "stop when |cos psi_i| falls below it")
      .def_rw("length_margin", &SimulationOptions::length_margin, "stop when l_i < length_margin l0_i")
      .def("check", [](const SimulationOptions& o, int nstate) { return exodyn::sim::checkOptions(o, nstate); },
           nb::arg("nstate"), "'' if the options can run a state of nstate components, else what is wrong.");

  m.def(
      "state_names",
      [](const exodyn::Model& model, const std::vector<LinkInputs>& inputs) {
        return exodyn::sim::stateNames(model, inputs);
      },
      nb::arg("model"), nb::arg("inputs"), "The names of the state components: phi_1.., psi_1.., elastic l_i, rates.");

  // ---- runs --------------------------------------------------------------------------------
  nb::class_<Simulation>(m, "Simulation",
                         "A simulation of a model: its inputs (one LinkInputs per link), initial state and "
                         "options; run it with exodyn.simulate or in exodyn.simulate_batch.")
      .def(
          "__init__",
          [](Simulation* self, const exodyn::Model& model, const VecIn& q0, std::optional<VecIn> qd0,
             std::optional<std::vector<LinkInputs>> inputs, std::optional<SimulationOptions> options) {
            const int n = model.nlinks();
            std::vector<LinkInputs> in = inputs ? std::move(*inputs) : std::vector<LinkInputs>();
            if (!inputs) in.resize(static_cast<std::size_t>(n));
            if (static_cast<int>(in.size()) != n)
              throw nb::value_error(("inputs: expected one LinkInputs per link (" + std::to_string(n) + "), found " +
                                     std::to_string(in.size()))
                                        .c_str());
            Eigen::VectorXd q = q0.vector(), qd = qd0 ? qd0->vector() : Eigen::VectorXd::Zero(model.nq());
            if (q.size() != model.nq() || qd.size() != model.nq())
              throw nb::value_error(("q0 and qd0 must have 3n = " + std::to_string(model.nq()) + " entries").c_str());
            new (self) Simulation{model, std::move(in), std::move(q), std::move(qd), options ? *options : SimulationOptions(), nullptr};
          },
          nb::arg("model"), nb::arg("q0"), nb::arg("qd0") = nb::none(), nb::arg("inputs") = nb::none(),
          nb::arg("options") = nb::none())
      .def_ro("model", &Simulation::model)
      .def_ro("inputs", &Simulation::inputs)
      .def_ro("q0", &Simulation::q0)
      .def_ro("qd0", &Simulation::qd0)
      .def_ro("options", &Simulation::options);

  nb::class_<RunOutput>(m, "_RunOutput", "The raw outcome of one run (wrapped by exodyn.SimulationResult).")
      .def_ro("columns", &RunOutput::columns)
      .def_prop_ro(
          "values",
          [](const RunOutput& r) {
            const std::size_t cols = r.columns.size();
            return nb::ndarray<nb::numpy, const double, nb::ndim<2>>(r.values.data(), {static_cast<std::size_t>(r.rows), cols},
                                                                     nb::handle());
          },
          nb::rv_policy::reference_internal, "rows x columns, a read-only view (no copy)")
      .def_ro("rows", &RunOutput::rows)
      .def_prop_ro("status", [](const RunOutput& r) { return exosim::statusName(r.result.status); })
      .def_prop_ro("message", [](const RunOutput& r) { return r.result.message; })
      .def_prop_ro("flag_name", [](const RunOutput& r) { return r.result.flag_name; })
      .def_prop_ro("t_final", [](const RunOutput& r) { return r.result.t_final; })
      .def_prop_ro("stats", [](const RunOutput& r) { return statsDict(r.result.stats); })
      .def_prop_ro("work", [](const RunOutput& r) {
        std::vector<std::tuple<std::string, double, double>> w;
        for (const auto& a : r.result.work) w.emplace_back(a.name, a.positive, a.negative);
        return w;
      })
      .def_prop_ro("work_in", [](const RunOutput& r) { return r.result.work_in; })
      .def_prop_ro("dissipated", [](const RunOutput& r) { return r.result.dissipated; })
      .def_prop_ro("max_energy_residual", [](const RunOutput& r) { return r.result.max_energy_residual; })
      .def_prop_ro("wall_time", [](const RunOutput& r) { return r.result.wall_time; })
      .def_ro("summary_json", &RunOutput::summary_json);

  nb::register_exception_translator([](const std::exception_ptr& p, void*) {
    try {
      std::rethrow_exception(p);
    } catch (const Interrupted& i) {
      PyErr_Restore(i.type, i.value, i.traceback);
    }
  });
  m.def(
      "_simulate",
      [](const Simulation& s) {
        std::vector<std::unique_ptr<RunOutput>> out = runBatch({BatchItem{nullptr, &s}}, 1);
        return std::move(out[0]);
      },
      nb::arg("simulation"), nb::call_guard<nb::gil_scoped_release>());

  // ---- exosim configs ----------------------------------------------------------------------
  nb::class_<PyConfig>(m, "_Config", "A loaded exosim config (wrapped by exodyn.Config).")
      .def_prop_ro("model", [](const PyConfig& c) { return c.cfg.model; })
      .def_prop_ro("names", [](const PyConfig& c) { return c.cfg.names; })
      .def_prop_ro("q", [](const PyConfig& c) { return c.cfg.q; })
      .def_prop_ro("qd", [](const PyConfig& c) { return c.cfg.qd; })
      .def_prop_ro("Q", [](const PyConfig& c) { return c.cfg.Q; })
      .def_prop_ro("inputs", [](const PyConfig& c) { return c.cfg.inputs; })
      .def_prop_ro("simulation", [](const PyConfig& c) { return c.cfg.simulation; })
      .def_prop_ro("has_t_end", [](const PyConfig& c) { return c.cfg.has_t_end; })
      .def_prop_ro("angles_in_degrees", [](const PyConfig& c) { return c.cfg.angles_in_degrees; })
      .def_prop_ro("coordinate_names", [](const PyConfig& c) { return c.cfg.coordinateNames(); })
      .def_prop_ro("state_names", [](const PyConfig& c) { return c.cfg.stateNames(); })
      .def_ro("source", &PyConfig::source)
      .def_ro("text", &PyConfig::text)
      .def_ro("base_dir", &PyConfig::base_dir)
      .def_ro("overrides", &PyConfig::overrides)
      .def("effective_yaml", [](const PyConfig& c) { return exosim::effectiveConfigYaml(c.cfg); })
      .def("simulation_spec", [](const PyConfig& c) {  // runs as exodyn.run(config)
        return Simulation{c.cfg.model, c.cfg.inputs, c.cfg.q, c.cfg.qd, c.cfg.simulation,
                          std::make_shared<const exosim::Config>(c.cfg)};
      });

  m.def(
      "_read_text_file",
      [](const std::string& path) {
        std::string text, error;
        const bool ok = exosim::readTextFile(path, &text, &error);
        return std::make_tuple(ok, ok ? text : error);
      },
      nb::arg("path"));
  m.def(
      "_load_config",
      [](const std::string& text, const std::string& source, const std::string& base_dir,
         const std::vector<std::string>& overrides) {
        exosim::LoadOptions options;
        options.base_dir = base_dir;
        options.overrides = overrides;
        exosim::LoadResult loaded = exosim::loadConfig(text, source, options);
        std::unique_ptr<PyConfig> c;
        if (loaded.ok()) c.reset(new PyConfig{std::move(*loaded.config), text, source, base_dir, overrides});
        return std::make_pair(std::move(c), diagnosticTuples(loaded.diagnostics));
      },
      nb::arg("text"), nb::arg("source"), nb::arg("base_dir"), nb::arg("overrides"));
  m.def(
      "_check_run_settings",
      [](const PyConfig& c) {
        std::ostringstream err;
        exosim::checkRunSettings(c.cfg, err);
        return err.str();
      },
      nb::arg("config"));
  m.def(
      "_run_config",
      [](const PyConfig& c) {
        std::vector<std::unique_ptr<RunOutput>> out = runBatch({BatchItem{&c, nullptr}}, 1);
        return std::move(out[0]);
      },
      nb::arg("config"), nb::call_guard<nb::gil_scoped_release>());
  m.def(
      "_evaluate",
      [](const PyConfig& c, bool mass_matrix) {
        exosim::Diagnostics diag(c.cfg.source);
        const auto r = exosim::evaluate(c.cfg, diag, exosim::evalOptionsFor(c.cfg.nlinks(), mass_matrix));
        return std::make_pair(r ? exosim::evalJson(*r) : std::string(), diagnosticTuples(diag));
      },
      nb::arg("config"), nb::arg("mass_matrix") = false);

  // ---- batches -----------------------------------------------------------------------------
  m.def(
      "_simulate_batch",
      [](const std::vector<nb::object>& objects, int threads) {
        std::vector<BatchItem> items;
        items.reserve(objects.size());
        for (std::size_t k = 0; k < objects.size(); ++k) {
          BatchItem item;
          if (nb::isinstance<PyConfig>(objects[k])) item.config = nb::cast<const PyConfig*>(objects[k]);
          else if (nb::isinstance<Simulation>(objects[k])) item.simulation = nb::cast<const Simulation*>(objects[k]);
          else throw nb::type_error(("item " + std::to_string(k) + ": expected a Config or a Simulation").c_str());
          items.push_back(item);
        }
        // `objects` holds a reference to each item while the GIL is released.
        nb::gil_scoped_release release;
        return runBatch(items, threads);
      },
      nb::arg("items"), nb::arg("threads"));
}

}  // namespace exodyn_py
