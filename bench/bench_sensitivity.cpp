// exodyn benchmarks — the cost of forward sensitivities (sim/sensitivity.hpp, docs/simulation.md
// §8): the same run without and with parameters, side by side in one process.
//
//   sens/<scenario>/p0     the run alone (Simulator, BDF, rtol 1e-8, outputs every 10 ms)
//   sens/<scenario>/p2     with 2 sensitivity parameters (a link's stiffness, a sine's amplitude)
//   sens/<scenario>/p4     with 4 (and a mass, an initial angle)
//                          (the defaults: directional evaluation, staggered corrector, the
//                          sensitivities outside CVODES' error test)
//   sens/<scenario>/p2_error_control       p2 with the sensitivities in the error test
//   sens/<scenario>/p2_dense               p2 with Sensitivity::Evaluation::Dense (the full
//                                          matrices at every call, the first implementation)
//   sens/<scenario>/p2_dense_error_control both: the first implementation as it was
//   sens/<scenario>/p2_simultaneous        p2 with CVODES' simultaneous corrector
//   sensrhs/<scenario>/p2  one sensitivity right-hand side for 2 directions (what CVODES
//                          calls per sensitivity evaluation) at a new (t, y), beside rhs
//                          (one plain RHS); p2_dense the same by the dense evaluation;
//                          p2_same_state at the (t, y) of the last call (CVODES' sensitivity
//                          Newton iterations: the partials are kept)
//   sensrhs/chain<n>/p2           the same on an n-link elastic chain (n = 3, 12; a stiffness
//                                 and a mass), beside rhs
//   sensrhs/chain<n>/p2_autodiff  the alternative of idea 1: f and its 2 directional
//                                 derivatives in one pass of forwardDynamicsRecursive on
//                                 AutoDiffScalar<2 fixed> (q, q̇ seeded with s_j, the model's
//                                 parameters with e_j); checked against p2 before timing
//
// Scenario leg3: the three-link leg of bench_simulation.cpp hanging from a fixed hip, with a
// sine torque at the hip and a prescribed knee-link length (k = 1e5 N/m), 2 s. The ratio
// p2 / p0 is the one reported (goal ≤ 3).
#include <benchmark/benchmark.h>

#include <Eigen/Core>
#include <unsupported/Eigen/AutoDiff>

#include <algorithm>
#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "bench_common.hpp"
#include "exodyn/exodyn.hpp"
#include "exodyn/sim/sensitivity.hpp"

namespace {

using exodyn::LinkInputs;
using exodyn::Signal;
using exodyn::Torque;
using exodyn::sim::SensitivityParameter;
using exodyn_bench::kPi;
using Par = SensitivityParameter;

struct Scenario {
  exodyn::Model model;
  std::vector<LinkInputs> inputs;
  Eigen::VectorXd q0, qd0;
  std::vector<Par> params;  ///< 4 parameters: the first 2 for p2
};

Scenario leg3() {
  Scenario s;
  s.model.setGravity(Eigen::Vector3d(-9.81, 0.0, 0.0));
  s.model.addLink(exodyn_bench::rod("thigh", exodyn::kBase, 7.0, 0.45, 0.43, 1e5, 20.0));
  s.model.addLink(exodyn_bench::rod("shank", 0, 3.5, 0.43, 0.43, 1e5, 20.0));
  s.model.addLink(exodyn_bench::rod("foot", 1, 1.2, 0.25, 0.43, 1e5, 20.0));
  s.inputs.assign(3, LinkInputs{});
  s.inputs[0].torque_phi = Torque::open(Signal::sine(0.0, 8.0, 3.0, 0.0));
  s.inputs[1].length_mode = exodyn::LengthMode::Prescribed;
  s.inputs[1].delta_length = Signal::sine(0.0, 0.01, 5.0, -0.6);
  s.q0.resize(9);
  s.qd0.resize(9);
  s.q0 << kPi - 0.3, kPi - 0.1, 0.5 * kPi + 0.2, 0.05, -0.03, 0.02, 0.451, 0.43, 0.25;
  s.qd0 << -1.5, 2.0, 0.5, 0.2, -0.1, 0.3, 0.0, 0.0, 0.0;
  s.params = {Par::linkParameter(0, exodyn::rules::kStiffness, "k1"),
              Par::signal(1, Par::Input::DeltaLength, Par::Field::Amplitude, "A2"),
              Par::linkParameter(2, exodyn::rules::kMass, "m3"), Par::initial(s.model.idxPsi(0), false, "psi1")};
  return s;
}

exodyn::sim::SimulationOptions twoSeconds() {
  exodyn::sim::SimulationOptions o;
  o.t_end = 2.0;
  o.rtol = 1e-8;
  o.dt_out = 0.01;
  return o;
}

using Evaluation = exodyn::sim::Sensitivity::Evaluation;
using Corrector = exodyn::sim::Sensitivity::Corrector;

struct Variant {
  bool error_control = false;
  Evaluation evaluation = Evaluation::Directional;
  Corrector corrector = Corrector::Staggered;
};

void runWith(benchmark::State& st, const Scenario& sc, int np, Variant v = {}) {
  exodyn::sim::SimulationResult last;
  for (auto _ : st) {
    exodyn::sim::Simulator sim(sc.model, sc.inputs, twoSeconds());
    std::vector<Par> p(sc.params.begin(), sc.params.begin() + np);
    std::unique_ptr<exodyn::sim::Sensitivity> sens;
    if (np > 0) {
      sens = std::make_unique<exodyn::sim::Sensitivity>(sim, p, v.error_control);
      sens->setEvaluation(v.evaluation);
      sens->setCorrector(v.corrector);
      sim.setHooks(sens.get());
    }
    last = sim.run(sc.q0, sc.qd0, [&](const exodyn::sim::SimulationSample&) {
      if (sens) benchmark::DoNotOptimize(sens->dq().data());
      return true;
    });
    if (!last.ok()) {
      st.SkipWithError(("simulation failed: " + last.flag_name + ": " + last.message).c_str());
      return;
    }
  }
  st.counters["steps"] = static_cast<double>(last.stats.steps);
  st.counters["rhs_evals"] = static_cast<double>(last.stats.rhs_evals);
  st.counters["params"] = np;
}

void sensRhs(benchmark::State& st, const Scenario& sc, int np, Evaluation e = Evaluation::Directional,
             bool same_state = false) {
  exodyn::sim::Simulator sim(sc.model, sc.inputs, twoSeconds());
  std::vector<Par> p(sc.params.begin(), sc.params.begin() + std::max(np, 1));
  exodyn::sim::Sensitivity sens(sim, p);
  sens.setEvaluation(e);
  auto& sys = sim.system();
  const int ns = sys.nstate();
  std::vector<double> y(static_cast<std::size_t>(ns)), S(static_cast<std::size_t>(ns * np), 0.1),
      Sd(S.size()), yd(y.size());
  sys.packState(sc.q0, sc.qd0, y.data());
  double t = 0.3;
  for (auto _ : st) {
    // A new (t, y) at each call (the partials are recomputed), unless same_state; the
    // plain right-hand side at (t, y) is evaluated by sensitivityRhs (as CVODES' f would).
    if (!same_state) t = t == 0.3 ? 0.3 + 1e-9 : 0.3;
    const bool ok = np > 0 ? sens.sensitivityRhs(t, y.data(), S.data(), Sd.data()) : sys.rhs(t, y.data(), yd.data());
    benchmark::DoNotOptimize(ok);
    benchmark::ClobberMemory();
  }
}

/// The chain scenario: an n-link elastic chain of bench_common (no inputs), a stiffness and
/// a mass as parameters, directions S (ns × 2) fixed.
struct ChainCase {
  exodyn::Model model;
  std::vector<LinkInputs> inputs;
  Eigen::VectorXd q, qd;
  std::vector<Par> params;
};

ChainCase chainCase(int n) {
  ChainCase c;
  c.model = exodyn_bench::makeChain(n);
  c.inputs.assign(static_cast<std::size_t>(n), LinkInputs{});
  const exodyn_bench::State s = exodyn_bench::randomState(c.model);
  c.q = s.q;
  c.qd = s.qd;
  c.params = {Par::linkParameter(0, exodyn::rules::kStiffness, "k1"),
              Par::linkParameter(n - 1, exodyn::rules::kMass, "m_n")};
  return c;
}

std::vector<double> chainDirections(int ns) {
  std::vector<double> S(static_cast<std::size_t>(2 * ns));
  for (std::size_t k = 0; k < S.size(); ++k) S[k] = std::sin(1.7 * static_cast<double>(k) + 0.3);
  return S;
}

/// Idea 1's AutoDiff route: q̈ and its derivative along (s_j, e_j) for j = 0, 1 in one pass.
class AutoDiffDirections {
 public:
  using AD = Eigen::AutoDiffScalar<Eigen::Vector2d>;
  explicit AutoDiffDirections(const ChainCase& c) : model_(adModel(c)), data_(model_), n_(c.model.nlinks()) {
    q_.resize(3 * n_);
    qd_.resize(3 * n_);
    Q_.resize(3 * n_);
    for (int k = 0; k < 3 * n_; ++k) Q_[k] = AD(0.0, Eigen::Vector2d::Zero());
  }
  /// ydot (ns) and Sdot (ns × 2) at the state (all coordinates free), directions S.
  void run(const Eigen::VectorXd& q, const Eigen::VectorXd& qd, const double* S, double* Sdot) {
    const int nq = 3 * n_, ns = 2 * nq;
    for (int k = 0; k < nq; ++k) {
      q_[k] = AD(q[k], Eigen::Vector2d(S[k], S[ns + k]));
      qd_[k] = AD(qd[k], Eigen::Vector2d(S[nq + k], S[ns + nq + k]));
    }
    const auto& qdd = exodyn::forwardDynamicsRecursive(model_, data_, q_, qd_, Q_);
    for (int k = 0; k < nq; ++k)
      for (int j = 0; j < 2; ++j) {
        Sdot[j * ns + k] = S[j * ns + nq + k];
        Sdot[j * ns + nq + k] = qdd[k].derivatives()[j];
      }
  }

 private:
  static exodyn::ModelTpl<AD> adModel(const ChainCase& c) {
    exodyn::ModelTpl<AD> m;
    const int n = c.model.nlinks();
    for (int i = 0; i < n; ++i) {
      exodyn::LinkTpl<AD> L = c.model.link(i).cast<AD>();
      for (AD* v : {&L.mass, &L.inertia, &L.com_ratio, &L.rest_length, &L.stiffness, &L.damping})
        v->derivatives() = Eigen::Vector2d::Zero();
      if (i == 0) L.stiffness.derivatives() = Eigen::Vector2d(1, 0);
      if (i == n - 1) L.mass.derivatives() += Eigen::Vector2d(0, 1);
      m.addLink(L);
    }
    m.setGravity(c.model.gravity().cast<AD>());
    return m;
  }
  exodyn::ModelTpl<AD> model_;
  exodyn::DataTpl<AD> data_;
  int n_;
  Eigen::Matrix<AD, Eigen::Dynamic, 1> q_, qd_, Q_;
};

void chainRhs(benchmark::State& st, int n, int mode) {  // mode 0: rhs, 1: p2, 2: p2_autodiff
  const ChainCase c = chainCase(n);
  exodyn::sim::Simulator sim(c.model, c.inputs, twoSeconds());
  exodyn::sim::Sensitivity sens(sim, c.params);
  auto& sys = sim.system();
  const int ns = sys.nstate();
  std::vector<double> y(static_cast<std::size_t>(ns)), yd(y.size()), S = chainDirections(ns), Sd(S.size()),
      Sad(S.size());
  sys.packState(c.q, c.qd, y.data());
  AutoDiffDirections ad(c);
  if (mode == 2) {  // the two routes agree before timing
    if (!sens.sensitivityRhs(0.0, y.data(), S.data(), Sd.data())) {
      st.SkipWithError("sensitivityRhs failed");
      return;
    }
    ad.run(c.q, c.qd, S.data(), Sad.data());
    double err = 0, scale = 1;
    for (std::size_t k = 0; k < S.size(); ++k) {
      err = std::max(err, std::abs(Sd[k] - Sad[k]));
      scale = std::max(scale, std::abs(Sd[k]));
    }
    if (err > 1e-9 * scale) {
      st.SkipWithError(("directional vs AutoDiff: relative error " + std::to_string(err / scale)).c_str());
      return;
    }
  }
  double t = 0.3;
  for (auto _ : st) {
    t = t == 0.3 ? 0.3 + 1e-9 : 0.3;  // a new (t, y) at each call
    if (mode == 0) benchmark::DoNotOptimize(sys.rhs(t, y.data(), yd.data()));
    else if (mode == 1) benchmark::DoNotOptimize(sens.sensitivityRhs(t, y.data(), S.data(), Sd.data()));
    else ad.run(c.q, c.qd, S.data(), Sad.data());
    benchmark::ClobberMemory();
  }
  st.counters["links"] = n;
}

}  // namespace

int main(int argc, char** argv) {
  static const Scenario leg = leg3();
  for (int np : {0, 2, 4})
    benchmark::RegisterBenchmark(("sens/leg3/p" + std::to_string(np)).c_str(),
                                 [np](benchmark::State& st) { runWith(st, leg, np); })
        ->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark("sens/leg3/p2_error_control",
                               [](benchmark::State& st) { runWith(st, leg, 2, Variant{true}); })
      ->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark("sens/leg3/p2_dense",
                               [](benchmark::State& st) { runWith(st, leg, 2, Variant{false, Evaluation::Dense}); })
      ->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark("sens/leg3/p2_dense_error_control",
                               [](benchmark::State& st) { runWith(st, leg, 2, Variant{true, Evaluation::Dense}); })
      ->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark("sens/leg3/p2_simultaneous", [](benchmark::State& st) {
    runWith(st, leg, 2, Variant{false, Evaluation::Directional, Corrector::Simultaneous});
  })->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark("sensrhs/leg3/rhs", [](benchmark::State& st) { sensRhs(st, leg, 0); })
      ->Unit(benchmark::kMicrosecond);
  benchmark::RegisterBenchmark("sensrhs/leg3/p2", [](benchmark::State& st) { sensRhs(st, leg, 2); })
      ->Unit(benchmark::kMicrosecond);
  benchmark::RegisterBenchmark("sensrhs/leg3/p2_dense", [](benchmark::State& st) { sensRhs(st, leg, 2, Evaluation::Dense); })
      ->Unit(benchmark::kMicrosecond);
  benchmark::RegisterBenchmark("sensrhs/leg3/p2_same_state",
                               [](benchmark::State& st) { sensRhs(st, leg, 2, Evaluation::Directional, true); })
      ->Unit(benchmark::kMicrosecond);
  for (int n : {3, 12})
    for (int mode : {0, 1, 2}) {
      const char* what[] = {"rhs", "p2", "p2_autodiff"};
      benchmark::RegisterBenchmark(("sensrhs/chain" + std::to_string(n) + "/" + what[mode]).c_str(),
                                   [n, mode](benchmark::State& st) { chainRhs(st, n, mode); })
          ->Unit(benchmark::kMicrosecond);
    }
  return exodyn_bench::runBenchmarks(argc, argv);
}
