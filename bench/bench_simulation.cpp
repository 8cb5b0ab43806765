// exodyn benchmarks — whole simulations with exodyn::sim::Simulator (CVODE), wall time per run.
//
//   sim/three_link/bdf              a leg (thigh, shank, foot) hanging from a fixed hip, axial
//                                   springs k = 1e5 N/m, 10 s at rtol 1e-8, BDF, outputs every
//                                   10 ms (the default dt_out)
//   sim/three_link/bdf_end_only     the same with outputs at t = 0 and 10 s only: the
//                                   difference is the cost of 1000 output samples
//   sim/three_link/adams            the same with Adams–Moulton (for the BDF/Jacobian choice)
//   sim/tree12/bdf                  the 12-link tree, 10 s, rtol 1e-8, BDF
//   sim/<three_link|tree12>/bdf_dense|bdf_krylov   BDF with its linear solver forced (bdf: auto)
//   sim/three_link/erk5|8, auto     the leg with ARKODE's explicit Runge–Kutta, and method auto
//   sim/tree12/adams, erk5, erk8    the tree with the other methods
//   sim/<three_link|tree12>_rigid/<method>, _prescribed0/<method>: every length rigid, or
//                                   prescribed with delta = 0 (the same motion)
//   sim/three_link_k<e>/<method>    the leg with k = 10^e N/m (method: auto's threshold)
//   sim/chain<n>/bdf_dense|bdf_krylov|adams|erk5   a hanging chain of n links (chain(n):
//                                   k = 1e5, c = 5, 0.1 kg, 0.1 m), 0.02 s at rtol 1e-6: the
//                                   crossover of linear_solver: auto (docs/simulation.md §5.4)
//   sim/chain100_1s/bdf_krylov, sim/chain1000_0.1s/bdf_krylov   issue #14's goals (long: not
//                                   in the CTest run)
//   step/chain/<solver>/<n>         the cost per step (manual time: run time / steps) over
//                                   n = 10 … 1000, with Google Benchmark's complexity fit
//   rhs/three_link, rhs/tree12      one right-hand side SimulationSystem::rhs (what the
//                                   integrator calls), at the initial state; rhs/tree12_rigid,
//                                   rhs/tree12_prescribed0 with every length imposed
//
// Gravity is (−9.81, 0, 0): hanging links point along −x, i.e. φ ≈ π, ψ ≈ 0, on the equator
// of the angle chart, far from its poles ψ = ±π/2 (docs/simulation.md §4). x is up, y is
// forward, z is lateral (ψ > 0 to the left).
//
// Counters: CVODE's steps, rhs_evals, jac_evals (and lin_rhs_evals, the right-hand sides of
// its difference-quotient Jacobians), exodyn's output_evals, and rhs_total = the sum of the
// three; us_per_rhs = wall time / rhs_total (an upper bound on the cost of one RHS).
#include <benchmark/benchmark.h>

#include <Eigen/Core>

#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include "bench_common.hpp"
#include "exodyn/exodyn.hpp"
#include "exodyn/sim/simulator.hpp"

namespace {

using exodyn::LinkInputs;
using exodyn::Model;
using exodyn::sim::SimulationOptions;
using exodyn_bench::kPi;

struct Scenario {
  Model model;
  std::vector<LinkInputs> inputs;
  Eigen::VectorXd q0, qd0;
};

/// The three-link leg: thigh 7 kg / 0.45 m, shank 3.5 kg / 0.43 m, foot 1.2 kg / 0.25 m,
/// COM at 0.43 of the length, rods of m l² / 12, k = 1e5 N/m, c = 20 N s/m (about 2 % of
/// critical for the thigh's axial mode). Released mid-swing: thigh 17° forward, knee
/// slightly flexed, foot pointing forward, with some rates in both angles.
Scenario threeLink(double k = 1e5) {
  Scenario s;
  s.model.setGravity(Eigen::Vector3d(-9.81, 0.0, 0.0));
  s.model.addLink(exodyn_bench::rod("thigh", exodyn::kBase, 7.0, 0.45, 0.43, k, 20.0));
  s.model.addLink(exodyn_bench::rod("shank", 0, 3.5, 0.43, 0.43, k, 20.0));
  s.model.addLink(exodyn_bench::rod("foot", 1, 1.2, 0.25, 0.43, k, 20.0));
  s.inputs.assign(3, LinkInputs{});
  s.q0.resize(9);
  s.qd0.resize(9);
  //        φ_1..3                              ψ_1..3             l_1..3
  s.q0 << kPi - 0.3, kPi - 0.1, 0.5 * kPi + 0.2, 0.05, -0.03, 0.02, 0.451, 0.43, 0.25;
  s.qd0 << -1.5, 2.0, 0.5, 0.2, -0.1, 0.3, 0.0, 0.0, 0.0;
  return s;
}

/// The 12-link tree of bench_common.hpp (k = 1e5 N/m, c = 50 N s/m on every link): pelvis,
/// legs and arms hang, the torso stands up (+x), held by PD motors on its absolute angles
/// (kp = 2000 N m/rad, kd = 200 N m s/rad). Legs and arms swing in antiphase.
Scenario tree12() {
  Scenario s;
  s.model = exodyn_bench::makeTree12(1e5, 50.0);
  s.model.setGravity(Eigen::Vector3d(-9.81, 0.0, 0.0));
  const int n = s.model.nlinks();
  s.inputs.assign(static_cast<std::size_t>(n), LinkInputs{});
  const int torso = 7;
  s.inputs[torso].torque_phi = exodyn::Torque::pd(exodyn::Signal::constant(0.0), 2000.0, 200.0);
  s.inputs[torso].torque_psi = exodyn::Torque::pd(exodyn::Signal::constant(0.0), 2000.0, 200.0);
  // Per link: φ, ψ, φ̇, ψ̇ (lengths at rest, length rates 0).
  const double init[12][4] = {
      {kPi, 0.0, 0.1, 0.0},                   // pelvis: hanging
      {kPi - 0.3, 0.10, -1.0, 0.1},           // l_thigh: forward
      {kPi - 0.1, 0.08, 1.5, 0.0},            // l_shank
      {0.5 * kPi + 0.2, 0.05, 0.5, 0.0},      // l_foot: pointing forward
      {kPi + 0.3, -0.10, 1.0, -0.1},          // r_thigh: backward
      {kPi + 0.4, -0.08, -1.5, 0.0},          // r_shank
      {0.5 * kPi + 0.1, -0.05, -0.5, 0.0},    // r_foot
      {0.0, 0.0, 0.1, 0.05},                  // torso: up
      {kPi + 0.2, 0.15, 0.8, 0.0},            // l_upper_arm: backward
      {kPi + 0.1, 0.15, -0.5, 0.0},           // l_forearm
      {kPi - 0.2, -0.15, -0.8, 0.0},          // r_upper_arm: forward
      {kPi - 0.4, -0.15, 0.5, 0.0},           // r_forearm
  };
  s.q0.resize(3 * n);
  s.qd0.setZero(3 * n);
  for (int i = 0; i < n; ++i) {
    s.q0[s.model.idxPhi(i)] = init[i][0];
    s.q0[s.model.idxPsi(i)] = init[i][1];
    s.q0[s.model.idxLength(i)] = s.model.link(i).rest_length;
    s.qd0[s.model.idxPhi(i)] = init[i][2];
    s.qd0[s.model.idxPsi(i)] = init[i][3];
  }
  return s;
}

/// A chain of n equal links hanging from O along −x (gravity −x): 0.1 kg, 0.1 m, COM at the
/// middle, rods of m l² / 12, k = 1e5 N/m, c = 5 N s/m (axial ω ≈ 1.4e3 rad/s: stiff).
/// Released from rest, turned (φ_i = π − 0.3 + 0.1 sin i, ψ_i = 0.05 cos i), each link
/// stretched by 1 mm.
Scenario chain(int n) {
  Scenario s;
  s.model.setGravity(Eigen::Vector3d(-9.81, 0.0, 0.0));
  for (int i = 0; i < n; ++i)
    s.model.addLink(exodyn_bench::rod("link" + std::to_string(i + 1), i - 1, 0.1, 0.1, 0.5, 1e5, 5.0));
  s.inputs.assign(static_cast<std::size_t>(n), LinkInputs{});
  s.q0.resize(3 * n);
  s.qd0.setZero(3 * n);
  for (int i = 0; i < n; ++i) {
    s.q0[s.model.idxPhi(i)] = kPi - 0.3 + 0.1 * std::sin(i);
    s.q0[s.model.idxPsi(i)] = 0.05 * std::cos(i);
    s.q0[s.model.idxLength(i)] = 0.101;
  }
  return s;
}

/// The scenario with every length imposed (rigid, or prescribed with delta = 0).
Scenario imposed(Scenario s, exodyn::LengthMode mode) {
  for (LinkInputs& in : s.inputs) in.length_mode = mode;
  return s;
}

using LinearSolver = SimulationOptions::LinearSolver;

/// A chain run: t_end, rtol 1e-6 (atol 1e-8), outputs every 10 ms, BDF with `solver` (or
/// another method).
SimulationOptions chainRun(double t_end, SimulationOptions::Method method, LinearSolver solver) {
  SimulationOptions o;
  o.t_end = t_end;
  o.rtol = 1e-6;
  o.atol = 1e-8;
  o.method = method;
  o.linear_solver = solver;
  return o;
}

SimulationOptions tenSeconds(SimulationOptions::Method method, double dt_out, int order = 5) {
  SimulationOptions o;
  o.t_end = 10.0;
  o.rtol = 1e-8;
  o.method = method;
  o.order = order;
  o.dt_out = dt_out;
  return o;
}

void runSimulation(benchmark::State& st, const Scenario& sc, const SimulationOptions& opt) {
  exodyn::sim::SimulationResult last;
  double wall = 0.0;
  for (auto _ : st) {
    exodyn::sim::Simulator sim(sc.model, sc.inputs, opt);  // setup is part of a run's cost
    last = sim.run(sc.q0, sc.qd0, nullptr);
    benchmark::DoNotOptimize(last.t_final);
    if (!last.ok()) {
      st.SkipWithError(("simulation failed: " + last.flag_name + ": " + last.message).c_str());
      return;
    }
    wall += last.wall_time;
  }
  const auto& s = last.stats;
  const double rhs_total = static_cast<double>(s.rhs_evals + s.lin_rhs_evals + s.output_evals);
  st.counters["steps"] = static_cast<double>(s.steps);
  st.counters["rhs_evals"] = static_cast<double>(s.rhs_evals);
  st.counters["jac_evals"] = static_cast<double>(s.jac_evals);
  st.counters["lin_rhs_evals"] = static_cast<double>(s.lin_rhs_evals);
  st.counters["output_evals"] = static_cast<double>(s.output_evals);
  st.counters["rhs_total"] = rhs_total;
  st.counters["err_test_fails"] = static_cast<double>(s.err_test_fails);
  st.counters["nonlin_iters"] = static_cast<double>(s.nonlin_iters);
  if (s.linear_solver == LinearSolver::Krylov) {
    st.counters["lin_iters"] = static_cast<double>(s.lin_iters);
    st.counters["prec_evals"] = static_cast<double>(s.prec_evals);
  }
  const double per_run = wall / static_cast<double>(st.iterations());
  st.counters["sim_wall_ms"] = 1e3 * per_run;  // Simulator's own clock, run() only
  st.counters["us_per_rhs"] = 1e6 * per_run / rhs_total;
}

/// The cost per step of a chain run: manual time = run() wall time / steps (setup included),
/// complexity N = links.
void runPerStep(benchmark::State& st, const SimulationOptions& opt) {
  const int n = static_cast<int>(st.range(0));
  const Scenario sc = chain(n);
  exodyn::sim::SimulationResult last;
  for (auto _ : st) {
    exodyn::sim::Simulator sim(sc.model, sc.inputs, opt);
    last = sim.run(sc.q0, sc.qd0, nullptr);
    if (!last.ok()) {
      st.SkipWithError(("simulation failed: " + last.flag_name + ": " + last.message).c_str());
      return;
    }
    st.SetIterationTime(last.wall_time / static_cast<double>(last.stats.steps));
  }
  st.SetComplexityN(n);
  st.counters["steps"] = static_cast<double>(last.stats.steps);
  st.counters["rhs_per_step"] = static_cast<double>(last.stats.rhs_evals + last.stats.lin_rhs_evals) /
                                static_cast<double>(last.stats.steps);
}

void runRhs(benchmark::State& st, const Scenario& sc) {
  exodyn::sim::SimulationSystem sys(sc.model, sc.inputs);
  std::vector<double> y(static_cast<std::size_t>(sys.nstate())), yd(y.size());
  sys.packState(sc.q0, sc.qd0, y.data());
  double t = 0.0;
  if (!sys.rhs(t, y.data(), yd.data())) {
    st.SkipWithError("the right-hand side failed at the initial state");
    return;
  }
  for (auto _ : st) {
    const bool ok = sys.rhs(t, y.data(), yd.data());
    benchmark::DoNotOptimize(ok);
    benchmark::DoNotOptimize(yd.data());
    benchmark::ClobberMemory();
  }
  st.counters["states"] = static_cast<double>(sys.nstate());
}

void registerAll() {
  using M = SimulationOptions::Method;
  static const Scenario leg = threeLink();
  static const Scenario tree = tree12();
  benchmark::RegisterBenchmark("sim/three_link/bdf", [](benchmark::State& st) {
    runSimulation(st, leg, tenSeconds(M::BDF, 0.01));
  })->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark("sim/three_link/bdf_end_only", [](benchmark::State& st) {
    runSimulation(st, leg, tenSeconds(M::BDF, 10.0));
  })->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark("sim/three_link/adams", [](benchmark::State& st) {
    runSimulation(st, leg, tenSeconds(M::Adams, 0.01));
  })->Unit(benchmark::kMillisecond);
  for (int order : {5, 8})
    benchmark::RegisterBenchmark(("sim/three_link/erk" + std::to_string(order)).c_str(), [order](benchmark::State& st) {
      runSimulation(st, leg, tenSeconds(M::ERK, 0.01, order));
    })->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark("sim/three_link/auto", [](benchmark::State& st) {
    runSimulation(st, leg, tenSeconds(M::Auto, 0.01));
  })->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark("sim/tree12/bdf", [](benchmark::State& st) {
    runSimulation(st, tree, tenSeconds(M::BDF, 0.01));
  })->Unit(benchmark::kMillisecond);
  // BDF's linear solvers forced (sim/<case>/bdf runs linear_solver: auto).
  for (const auto& c : {std::pair<const char*, const Scenario*>{"three_link", &leg}, {"tree12", &tree}})
    for (auto ls : {LinearSolver::Dense, LinearSolver::Krylov}) {
      const Scenario* p = c.second;
      benchmark::RegisterBenchmark(("sim/" + std::string(c.first) + "/bdf_" + exodyn::sim::linearSolverName(ls)).c_str(),
                                   [p, ls](benchmark::State& st) {
                                     SimulationOptions o = tenSeconds(M::BDF, 0.01);
                                     o.linear_solver = ls;
                                     runSimulation(st, *p, o);
                                   })
          ->Unit(benchmark::kMillisecond);
    }
  benchmark::RegisterBenchmark("sim/tree12/adams", [](benchmark::State& st) {
    runSimulation(st, tree, tenSeconds(M::Adams, 0.01));
  })->Unit(benchmark::kMillisecond);
  for (int order : {5, 8})
    benchmark::RegisterBenchmark(("sim/tree12/erk" + std::to_string(order)).c_str(), [order](benchmark::State& st) {
      runSimulation(st, tree, tenSeconds(M::ERK, 0.01, order));
    })->Unit(benchmark::kMillisecond);
  // Rigid links (length: {mode: rigid}) against prescribed delta = 0, every length imposed.
  static const Scenario legR = imposed(leg, exodyn::LengthMode::Rigid), legP = imposed(leg, exodyn::LengthMode::Prescribed);
  static const Scenario treeR = imposed(tree, exodyn::LengthMode::Rigid), treeP = imposed(tree, exodyn::LengthMode::Prescribed);
  const std::pair<const char*, const Scenario*> imposed_cases[] = {
      {"three_link_rigid", &legR}, {"three_link_prescribed0", &legP}, {"tree12_rigid", &treeR}, {"tree12_prescribed0", &treeP}};
  for (const auto& c : imposed_cases)
    for (auto m : {M::BDF, M::Adams, M::ERK}) {
      const Scenario* p = c.second;
      benchmark::RegisterBenchmark(("sim/" + std::string(c.first) + "/" + exodyn::sim::integrationMethodName(m)).c_str(),
                                   [p, m](benchmark::State& st) { runSimulation(st, *p, tenSeconds(m, 0.01)); })
          ->Unit(benchmark::kMillisecond);
    }
  benchmark::RegisterBenchmark("rhs/tree12_rigid", [](benchmark::State& st) { runRhs(st, treeR); })
      ->Unit(benchmark::kMicrosecond);
  benchmark::RegisterBenchmark("rhs/tree12_prescribed0", [](benchmark::State& st) { runRhs(st, treeP); })
      ->Unit(benchmark::kMicrosecond);
  // method: auto's threshold (docs/simulation.md §5.2): the leg with softer and stiffer
  // springs under each method.
  static const Scenario legs[] = {threeLink(1e2), threeLink(1e3), threeLink(1e4), threeLink(1e6)};
  for (const Scenario& sc : legs) {
    const std::string k = "k" + std::to_string(static_cast<int>(std::log10(sc.model.link(0).stiffness)));
    for (auto m : {M::BDF, M::Adams, M::ERK}) {
      const Scenario* p = &sc;
      benchmark::RegisterBenchmark(("sim/three_link_" + k + "/" + exodyn::sim::integrationMethodName(m)).c_str(),
                                   [p, m](benchmark::State& st) { runSimulation(st, *p, tenSeconds(m, 0.01)); })
          ->Unit(benchmark::kMillisecond);
    }
  }
  // Chains (docs/simulation.md §5.4): the dense/Krylov crossover, the goals, the cost per step.
  for (int n : {3, 5, 10, 20, 50}) {
    const std::string name = "sim/chain" + std::to_string(n) + "/";
    const std::pair<const char*, SimulationOptions> runs[] = {
        {"bdf_dense", chainRun(0.02, M::BDF, LinearSolver::Dense)},
        {"bdf_krylov", chainRun(0.02, M::BDF, LinearSolver::Krylov)},
        {"adams", chainRun(0.02, M::Adams, LinearSolver::Auto)},
        {"erk5", chainRun(0.02, M::ERK, LinearSolver::Auto)}};
    for (const auto& r : runs) {
      const SimulationOptions o = r.second;
      benchmark::RegisterBenchmark((name + r.first).c_str(), [n, o](benchmark::State& st) {
        runSimulation(st, chain(n), o);
      })->Unit(benchmark::kMillisecond);
    }
  }
  benchmark::RegisterBenchmark("sim/chain100_1s/bdf_krylov", [](benchmark::State& st) {
    runSimulation(st, chain(100), chainRun(1.0, M::BDF, LinearSolver::Krylov));
  })->Unit(benchmark::kMillisecond)->Iterations(1);
  benchmark::RegisterBenchmark("sim/chain1000_0.1s/bdf_krylov", [](benchmark::State& st) {
    runSimulation(st, chain(1000), chainRun(0.1, M::BDF, LinearSolver::Krylov));
  })->Unit(benchmark::kMillisecond)->Iterations(1);
  const std::pair<const char*, SimulationOptions> per_step[] = {
      {"step/chain/bdf_krylov", chainRun(2e-3, M::BDF, LinearSolver::Krylov)},
      {"step/chain/adams", chainRun(2e-3, M::Adams, LinearSolver::Auto)},
      {"step/chain/erk5", chainRun(2e-3, M::ERK, LinearSolver::Auto)}};
  for (const auto& r : per_step) {
    const SimulationOptions o = r.second;
    benchmark::RegisterBenchmark(r.first, [o](benchmark::State& st) { runPerStep(st, o); })
        ->RangeMultiplier(10)
        ->Range(10, 1000)
        ->UseManualTime()
        ->Iterations(2)  // manual time per step: min_time would mean thousands of runs
        ->Complexity(benchmark::oN)
        ->Unit(benchmark::kMicrosecond);
  }
  benchmark::RegisterBenchmark("rhs/three_link", [](benchmark::State& st) { runRhs(st, leg); })
      ->Unit(benchmark::kMicrosecond);
  benchmark::RegisterBenchmark("rhs/tree12", [](benchmark::State& st) { runRhs(st, tree); })
      ->Unit(benchmark::kMicrosecond);
}

}  // namespace

int main(int argc, char** argv) {
  registerAll();
  return exodyn_bench::runBenchmarks(argc, argv);
}
