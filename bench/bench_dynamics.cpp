// exodyn benchmarks — the dynamics terms and algorithms, time per call.
//
// Algorithms: massMatrix, coriolis, gravity, bias (all of h), inverseDynamics,
// forwardDynamics_dense (M, h, dense LLT), forwardDynamicsRecursive (O(n)) and
// factorMass_solveMass (computeFrames + factorMass + one solveMass: the O(n) counterpart of
// forming M and solving with it).
// Families (name/n, n = number of links, 3n coordinates):
//   chain/<algorithm>/n   n = 1, 3, 12, 100, 1000, with Google Benchmark's complexity fit
//                         over n (O(N) for the O(n) paths, O(N²) for the mass matrix,
//                         O(N³) for dense forward dynamics)
//   tree12/<algorithm>    the 12-link tree of bench_common.hpp (pelvis, two legs of three,
//                         torso, two arms of two)
// The dense paths (massMatrix and forwardDynamics, i.e. M and its Cholesky factor) stop at
// 100 links: at 1000 links M is 3000 × 3000 (72 MB) and one LLT is ~9·10⁹ flops.
//
// Before timing, every forward-dynamics case checks itself (inverseDynamics of its own q̈
// must give back Q) and stops with an error if it does not: a fast wrong answer is no result.
#include <benchmark/benchmark.h>

#include <Eigen/Core>

#include <string>
#include <vector>

#include "bench_common.hpp"
#include "exodyn/exodyn.hpp"

namespace {

using exodyn::Data;
using exodyn::Model;
using exodyn_bench::State;

enum class Algo {
  MassMatrix, Coriolis, Gravity, Bias, InverseDynamics, FdDense, FdRecursive, MassFactorSolve,
};

const char* algoName(Algo a) {
  switch (a) {
    case Algo::MassMatrix: return "massMatrix";
    case Algo::Coriolis: return "coriolis";
    case Algo::Gravity: return "gravity";
    case Algo::Bias: return "bias";
    case Algo::InverseDynamics: return "inverseDynamics";
    case Algo::FdDense: return "forwardDynamics_dense";
    case Algo::FdRecursive: return "forwardDynamicsRecursive";
    case Algo::MassFactorSolve: return "factorMass_solveMass";
  }
  return "?";
}

/// |ID(q, q̇, FD(q, q̇, Q)) − Q| / (1 + |Q|): the self-check of a forward-dynamics result.
double fdResidual(const Model& m, const State& s, const Eigen::VectorXd& qdd) {
  Data d(m);
  exodyn::inverseDynamics(m, d, s.q, s.qd, qdd);
  return (d.tau - s.Q).norm() / (1.0 + s.Q.norm());
}

template <Algo algo>
void runAlgo(benchmark::State& st, const Model& m) {
  const State s = exodyn_bench::randomState(m);
  Data d(m);
  // Self-check of the forward-dynamics paths (outside the timed loop).
  if constexpr (algo == Algo::FdDense || algo == Algo::FdRecursive) {
    bool ok = true;
    if constexpr (algo == Algo::FdDense) {
      exodyn::forwardDynamics(m, d, s.q, s.qd, s.Q);
      ok = d.llt.info() == Eigen::Success;
    } else {
      exodyn::forwardDynamicsRecursive(m, d, s.q, s.qd, s.Q);
      ok = d.mass_factor_info == Eigen::Success;
    }
    const double r = ok ? fdResidual(m, s, d.qdd) : -1.0;
    if (!ok || !(r < 1e-8)) {
      st.SkipWithError(("self-check failed: " + std::string(ok ? "residual " + std::to_string(r)
                                                                : "factorization failed"))
                           .c_str());
      return;
    }
  }
  Eigen::VectorXd x = s.Q;
  if constexpr (algo == Algo::MassFactorSolve) {
    // Self-check, O(n) at every size: M x = ID(q, 0, x) − ID(q, 0, 0) must equal Q.
    exodyn::computeFrames(m, d, s.q);
    exodyn::factorMass(m, d);
    exodyn::solveMass(m, d, s.Q, x);
    Data di(m);
    const Eigen::VectorXd zero = Eigen::VectorXd::Zero(s.Q.size());
    const Eigen::VectorXd h0 = exodyn::inverseDynamics(m, di, s.q, zero, zero);
    const Eigen::VectorXd Mx = exodyn::inverseDynamics(m, di, s.q, zero, x) - h0;
    const double r = (Mx - s.Q).norm() / (1.0 + s.Q.norm());
    if (d.mass_factor_info != Eigen::Success || !(r < 1e-8)) {
      st.SkipWithError(("self-check failed: M x - Q residual " + std::to_string(r)).c_str());
      return;
    }
  }
  for (auto _ : st) {
    if constexpr (algo == Algo::MassMatrix) {
      benchmark::DoNotOptimize(exodyn::massMatrix(m, d, s.q).data());
    } else if constexpr (algo == Algo::Coriolis) {
      benchmark::DoNotOptimize(exodyn::coriolis(m, d, s.q, s.qd).data());
    } else if constexpr (algo == Algo::Gravity) {
      benchmark::DoNotOptimize(exodyn::gravity(m, d, s.q).data());
    } else if constexpr (algo == Algo::Bias) {
      benchmark::DoNotOptimize(exodyn::bias(m, d, s.q, s.qd).data());
    } else if constexpr (algo == Algo::InverseDynamics) {
      benchmark::DoNotOptimize(exodyn::inverseDynamics(m, d, s.q, s.qd, s.qdd).data());
    } else if constexpr (algo == Algo::FdDense) {
      benchmark::DoNotOptimize(exodyn::forwardDynamics(m, d, s.q, s.qd, s.Q).data());
    } else if constexpr (algo == Algo::FdRecursive) {
      benchmark::DoNotOptimize(exodyn::forwardDynamicsRecursive(m, d, s.q, s.qd, s.Q).data());
    } else {
      // The O(n) counterpart of M + LLT + solve: frames, factor, one solve M x = Q.
      exodyn::computeFrames(m, d, s.q);
      benchmark::DoNotOptimize(exodyn::factorMass(m, d));
      exodyn::solveMass(m, d, s.Q, x);
      benchmark::DoNotOptimize(x.data());
    }
    benchmark::ClobberMemory();
  }
  st.counters["dof"] = 3.0 * m.nlinks();
}

using Runner = void (*)(benchmark::State&, const Model&);

void registerAll() {
  const std::vector<int> all_sizes = {1, 3, 12, 100, 1000};
  const std::vector<int> dense_sizes = {1, 3, 12, 100};  // see the header comment
  struct Family {
    Algo algo;
    Runner run;
    benchmark::BigO complexity;
    bool dense;
  };
  const Family families[] = {
      // massMatrix fills n·depth blocks: n²/2 for a chain (and zeroes the 9n² of M).
      {Algo::MassMatrix, &runAlgo<Algo::MassMatrix>, benchmark::oNSquared, true},
      {Algo::Coriolis, &runAlgo<Algo::Coriolis>, benchmark::oN, false},
      {Algo::Gravity, &runAlgo<Algo::Gravity>, benchmark::oN, false},
      {Algo::Bias, &runAlgo<Algo::Bias>, benchmark::oN, false},
      {Algo::InverseDynamics, &runAlgo<Algo::InverseDynamics>, benchmark::oN, false},
      {Algo::FdDense, &runAlgo<Algo::FdDense>, benchmark::oNCubed, true},
      {Algo::FdRecursive, &runAlgo<Algo::FdRecursive>, benchmark::oN, false},
      {Algo::MassFactorSolve, &runAlgo<Algo::MassFactorSolve>, benchmark::oN, false},
  };
  for (const Family& f : families) {
    const Runner run = f.run;
    auto* b = benchmark::RegisterBenchmark(
        (std::string("chain/") + algoName(f.algo)).c_str(), [run](benchmark::State& st) {
          const int n = static_cast<int>(st.range(0));
          run(st, exodyn_bench::makeChain(n));
          st.SetComplexityN(n);
        });
    for (int n : f.dense ? dense_sizes : all_sizes) b->Arg(n);
    b->ArgName("n")->Complexity(f.complexity)->Unit(benchmark::kMicrosecond);
  }
  for (const Family& f : families) {
    const Runner run = f.run;
    benchmark::RegisterBenchmark(
        (std::string("tree12/") + algoName(f.algo)).c_str(),
        [run](benchmark::State& st) { run(st, exodyn_bench::makeTree12()); })
        ->Unit(benchmark::kMicrosecond);
  }
}

}  // namespace

int main(int argc, char** argv) {
  registerAll();
  return exodyn_bench::runBenchmarks(argc, argv);
}
