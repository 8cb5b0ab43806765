// exodyn benchmarks — the cost of forward sensitivities (sim/sensitivity.hpp, docs/simulation.md
// §8): the same run without and with parameters, side by side in one process.
//
//   sens/<scenario>/p0     the run alone (Simulator, BDF, rtol 1e-8, outputs every 10 ms)
//   sens/<scenario>/p2     with 2 sensitivity parameters (a link's stiffness, a sine's amplitude)
//   sens/<scenario>/p4     with 4 (and a mass, an initial angle)
//   sens/<scenario>/p2_no_error_control  p2 with the sensitivities outside CVODES' error test
//   sensrhs/<scenario>/p2  one sensitivity right-hand side for 2 directions (what CVODES
//                          calls per sensitivity evaluation), beside rhs (one plain RHS)
//
// Scenario leg3: the three-link leg of bench_simulation.cpp hanging from a fixed hip, with a
// sine torque at the hip and a prescribed knee-link length (k = 1e5 N/m), 2 s. The ratio
// p2 / p0 is the one reported (goal ≤ 3).
#include <benchmark/benchmark.h>

#include <Eigen/Core>

#include <algorithm>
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

void runWith(benchmark::State& st, const Scenario& sc, int np, bool error_control = true) {
  exodyn::sim::SimulationResult last;
  for (auto _ : st) {
    exodyn::sim::Simulator sim(sc.model, sc.inputs, twoSeconds());
    std::vector<Par> p(sc.params.begin(), sc.params.begin() + np);
    std::unique_ptr<exodyn::sim::Sensitivity> sens;
    if (np > 0) {
      sens = std::make_unique<exodyn::sim::Sensitivity>(sim, p, error_control);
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

void sensRhs(benchmark::State& st, const Scenario& sc, int np) {
  exodyn::sim::Simulator sim(sc.model, sc.inputs, twoSeconds());
  std::vector<Par> p(sc.params.begin(), sc.params.begin() + std::max(np, 1));
  exodyn::sim::Sensitivity sens(sim, p);
  auto& sys = sim.system();
  const int ns = sys.nstate();
  std::vector<double> y(static_cast<std::size_t>(ns)), S(static_cast<std::size_t>(ns * np), 0.1),
      Sd(S.size()), yd(y.size());
  sys.packState(sc.q0, sc.qd0, y.data());
  for (auto _ : st) {
    const bool ok = np > 0 ? sens.sensitivityRhs(0.3, y.data(), S.data(), Sd.data()) : sys.rhs(0.3, y.data(), yd.data());
    benchmark::DoNotOptimize(ok);
    benchmark::ClobberMemory();
  }
}

}  // namespace

int main(int argc, char** argv) {
  static const Scenario leg = leg3();
  for (int np : {0, 2, 4})
    benchmark::RegisterBenchmark(("sens/leg3/p" + std::to_string(np)).c_str(),
                                 [np](benchmark::State& st) { runWith(st, leg, np); })
        ->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark("sens/leg3/p2_no_error_control", [](benchmark::State& st) { runWith(st, leg, 2, false); })
      ->Unit(benchmark::kMillisecond);
  for (int np : {0, 2})
    benchmark::RegisterBenchmark((np ? "sensrhs/leg3/p2" : "sensrhs/leg3/rhs"),
                                 [np](benchmark::State& st) { sensRhs(st, leg, np); })
        ->Unit(benchmark::kMicrosecond);
  return exodyn_bench::runBenchmarks(argc, argv);
}
