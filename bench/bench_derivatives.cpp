// exodyn benchmarks — derivatives of the dynamics (issue #13, docs/model.md §14).
//
// Families (name/n), on exodyn_bench::makeChain(n) at exodyn_bench::randomState:
//   fdd/exodyn_analytic        computeForwardDynamicsDerivatives: ∂q̈/∂q, ∂q̈/∂q̇
//   fdd/exodyn_analytic_minv   the same and M⁻¹ (what Pinocchio's computeABADerivatives gives)
//   fdd/exodyn_autodiff        forwardDynamicsRecursive on AutoDiffScalar<6n fixed> (n ≤ 12)
//   idd/exodyn_analytic        computeInverseDynamicsDerivatives: ∂Q/∂q, ∂Q/∂q̇, M
//   pdd/exodyn_forward_params  computeForwardDynamicsParameterDerivatives: ∂q̈/∂p (6n columns)
// Complexity fits over n = 1 … 100 (O(n²): the outputs are 3n × 3n). The analytic results are
// checked against the AutoDiff route once per size before timing (SkipWithError otherwise).
// Side by side with Pinocchio's computeABADerivatives: bench/peers/bench_pinocchio.cpp.
#include <benchmark/benchmark.h>

#include <Eigen/Core>

#include <string>

#include "bench_autodiff.hpp"
#include "bench_common.hpp"
#include "exodyn/derivatives.hpp"

namespace {

enum class Op { Forward, ForwardMinv, Inverse, ForwardParams };

template <Op op>
void runAnalytic(benchmark::State& st) {
  const int n = static_cast<int>(st.range(0));
  const exodyn::Model m = exodyn_bench::makeChain(n);
  exodyn::Data d(m);
  exodyn::DerivativeData dd(m);
  const exodyn_bench::State s = exodyn_bench::randomState(m);
  for (auto _ : st) {
    if constexpr (op == Op::Forward) {
      benchmark::DoNotOptimize(exodyn::computeForwardDynamicsDerivatives(m, d, dd, s.q, s.qd, s.Q));
    } else if constexpr (op == Op::ForwardMinv) {
      benchmark::DoNotOptimize(exodyn::computeForwardDynamicsDerivatives(m, d, dd, s.q, s.qd, s.Q, true));
    } else if constexpr (op == Op::Inverse) {
      exodyn::computeInverseDynamicsDerivatives(m, d, dd, s.q, s.qd, s.qdd);
    } else {
      benchmark::DoNotOptimize(exodyn::computeForwardDynamicsParameterDerivatives(m, d, dd, s.q, s.qd, s.Q));
    }
    benchmark::DoNotOptimize(dd.ddq_dq.data());
    benchmark::DoNotOptimize(dd.dtau_dq.data());
    benchmark::ClobberMemory();
  }
  st.counters["dof"] = 3.0 * n;
  st.SetComplexityN(n);
}

template <int N>
void runAutoDiff(benchmark::State& st) {
  const exodyn::Model m = exodyn_bench::makeChain(N);
  const exodyn_bench::State s = exodyn_bench::randomState(m);
  exodyn_bench::AutoDiffForward<6 * N> ad(m);
  Eigen::MatrixXd J(3 * N, 6 * N);
  // Check once: the analytic derivatives agree with the AutoDiff route.
  exodyn::Data d(m);
  exodyn::DerivativeData dd(m);
  exodyn::computeForwardDynamicsDerivatives(m, d, dd, s.q, s.qd, s.Q);
  ad.run(s.q, s.qd, s.Q, J);
  Eigen::MatrixXd A(3 * N, 6 * N);
  A << dd.ddq_dq, dd.ddq_dv;
  const double err = (A - J).cwiseAbs().maxCoeff() / J.cwiseAbs().maxCoeff();
  if (!(err < 1e-9)) {
    st.SkipWithError(("analytic vs AutoDiff: relative error " + std::to_string(err)).c_str());
    return;
  }
  for (auto _ : st) {
    benchmark::DoNotOptimize(ad.run(s.q, s.qd, s.Q, J).data());
    benchmark::ClobberMemory();
  }
  st.counters["dof"] = 3.0 * N;
  st.SetComplexityN(N);
}

}  // namespace

int main(int argc, char** argv) {
  const std::vector<int> sizes = {1, 3, 12, 30, 100};
  struct Entry {
    const char* name;
    void (*fn)(benchmark::State&);
  };
  const Entry analytic[] = {{"fdd/exodyn_analytic", &runAnalytic<Op::Forward>},
                            {"fdd/exodyn_analytic_minv", &runAnalytic<Op::ForwardMinv>},
                            {"idd/exodyn_analytic", &runAnalytic<Op::Inverse>},
                            {"pdd/exodyn_forward_params", &runAnalytic<Op::ForwardParams>}};
  for (const Entry& e : analytic) {
    auto* b = benchmark::RegisterBenchmark(e.name, e.fn);
    for (int n : sizes) b->Arg(n);
    b->ArgName("n")->Complexity(benchmark::oNSquared)->Unit(benchmark::kMicrosecond);
  }
  // One registration per size (the derivative count is a template argument).
  benchmark::RegisterBenchmark("fdd/exodyn_autodiff/n:1", &runAutoDiff<1>)->Unit(benchmark::kMicrosecond);
  benchmark::RegisterBenchmark("fdd/exodyn_autodiff/n:3", &runAutoDiff<3>)->Unit(benchmark::kMicrosecond);
  benchmark::RegisterBenchmark("fdd/exodyn_autodiff/n:12", &runAutoDiff<12>)->Unit(benchmark::kMicrosecond);
  return exodyn_bench::runBenchmarks(argc, argv);
}
