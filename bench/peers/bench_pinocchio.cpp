// exodyn benchmarks — peer: the same chains in Pinocchio and in exodyn, side by side.
//
// A chain of n links has 3n DOF in both libraries. In Pinocchio each link is a revolute-z
// joint, then a revolute-y joint, then a prismatic-x joint (the rod's length), and the
// link's body hangs on the prismatic joint's frame, which sits at the rod's distal end: mass
// m_i with its COM at −(1 − n_i) l0_i along x and the inertia of a thin rod about it,
// diag(ε, I_i, I_i) with I_i = m_i l0_i² / 12 (ε = 1e-3 I_i, a tiny spin inertia: an exact
// zero makes the spatial inertia only semidefinite). The next link's revolute-z joint sits
// on that frame. The exodyn chain is exodyn_bench::makeChain(n): the same masses, lengths,
// COM ratios and inertias. The two models are alike in structure and cost, not identical
// in their dynamics (Pinocchio's angles are relative and its COM is rigidly attached to the
// distal end; exodyn's angles are absolute and its COM slides with n_i l_i).
//
// Families (name/n):
//   fd/pinocchio_aba           ABA, Convention::LOCAL (Pinocchio's default)
//   fd/pinocchio_aba_world     ABA, Convention::WORLD (the faster one in Pinocchio 3+)
//   fd/exodyn_recursive        forwardDynamicsRecursive (O(n))
//   fd/exodyn_dense            forwardDynamics (massMatrix + bias + dense LLT)
//   mass/pinocchio_crba        CRBA (upper triangle of M only)
//   mass/exodyn_massMatrix     massMatrix (full M)
//   mass_chol/pinocchio_crba_cholesky   CRBA + cholesky::decompose + cholesky::solve
//   mass_chol/exodyn_massMatrix_llt     massMatrix + Eigen LLT compute + solveInPlace
//   mass_chol/exodyn_factorMass_solveMass  computeFrames + factorMass + solveMass (O(n))
//   id/pinocchio_rnea          RNEA
//   id/exodyn_inverseDynamics  inverseDynamics (O(n))
//   fdd/pinocchio_aba_derivatives      computeABADerivatives (∂q̈/∂q, ∂q̈/∂v, M⁻¹)
//   fdd/exodyn_analytic                computeForwardDynamicsDerivatives (∂q̈/∂q, ∂q̈/∂q̇)
//   fdd/exodyn_analytic_minv           the same and M⁻¹ (the outputs of computeABADerivatives)
//   fdd/exodyn_autodiff                forwardDynamicsRecursive on AutoDiffScalar (n ≤ 12)
// at n = 1, 3, 12, 100 links. After the run, tables of the ratios Pinocchio / exodyn per
// pair and n, in real and in CPU time (this run's own figures; medians when
// --benchmark_repetitions > 1). On a shared machine prefer the CPU-time table and
// --benchmark_repetitions=10 --benchmark_enable_random_interleaving=true.
//
// Pinocchio is used header-only (no precompiled instantiations: bench/peers/CMakeLists.txt),
// so both libraries are compiled by the same compiler with the same flags.
#include <benchmark/benchmark.h>

#include <pinocchio/algorithm/aba-derivatives.hpp>
#include <pinocchio/algorithm/aba.hpp>
#include <pinocchio/algorithm/cholesky.hpp>
#include <pinocchio/algorithm/crba.hpp>
#include <pinocchio/algorithm/rnea.hpp>
#include <pinocchio/config.hpp>
#include <pinocchio/multibody.hpp>

#include <Eigen/Core>

#include <unistd.h>

#include <cstdio>
#include <cstring>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "bench_autodiff.hpp"
#include "bench_common.hpp"
#include "exodyn/exodyn.hpp"

namespace {

namespace pin = pinocchio;
using exodyn_bench::Rng;

const std::vector<int> kSizes = {1, 3, 12, 100};

/// The Pinocchio twin of exodyn_bench::makeChain(n) (see the header comment).
pin::Model pinocchioChain(const exodyn::Model& em) {
  pin::Model model;
  model.gravity.linear(Eigen::Vector3d(em.gravity()));
  pin::JointIndex parent = 0;  // the universe
  for (int i = 0; i < em.nlinks(); ++i) {
    const exodyn::Link& L = em.link(i);
    const std::string id = std::to_string(i + 1);
    const pin::JointIndex jz = model.addJoint(parent, pin::JointModelRZ(), pin::SE3::Identity(), "rz_" + id);
    const pin::JointIndex jy = model.addJoint(jz, pin::JointModelRY(), pin::SE3::Identity(), "ry_" + id);
    const pin::JointIndex jx = model.addJoint(jy, pin::JointModelPX(), pin::SE3::Identity(), "px_" + id);
    const Eigen::Vector3d com(-(1.0 - L.com_ratio) * L.rest_length, 0.0, 0.0);
    const Eigen::Matrix3d I = Eigen::Vector3d(1e-3 * L.inertia, L.inertia, L.inertia).asDiagonal();
    model.appendBodyToJoint(jx, pin::Inertia(L.mass, com, I), pin::SE3::Identity());
    parent = jx;
  }
  return model;
}

/// q (angles in [−π, π), lengths within ±5 % of l0), v in [−1, 1), τ in [−5, 5).
struct PinState {
  Eigen::VectorXd q, v, a, tau;
};
PinState pinocchioState(const pin::Model& model, const exodyn::Model& em, std::uint64_t seed = 7) {
  Rng rng(seed);
  PinState s;
  s.q.resize(model.nq);
  s.v.resize(model.nv);
  s.a.resize(model.nv);
  s.tau.resize(model.nv);
  for (int i = 0; i < em.nlinks(); ++i) {
    s.q[3 * i + 0] = rng.uniform(-exodyn_bench::kPi, exodyn_bench::kPi);
    s.q[3 * i + 1] = rng.uniform(-1.2, 1.2);
    s.q[3 * i + 2] = em.link(i).rest_length * rng.uniform(0.95, 1.05);
  }
  for (int k = 0; k < model.nv; ++k) {
    s.v[k] = rng.uniform(-1.0, 1.0);
    s.a[k] = rng.uniform(-1.0, 1.0);
    s.tau[k] = rng.uniform(-5.0, 5.0);
  }
  return s;
}

enum class Op {
  PinAba, PinAbaWorld, PinCrba, PinCrbaCholesky, PinRnea, PinAbaDerivatives,
  ExoFdRecursive, ExoFdDense, ExoMass, ExoMassLlt, ExoMassFactorSolve, ExoId,
  ExoFdDerivatives, ExoFdDerivativesMinv,
};

/// One chain per n in both libraries, built once and shared by every Pinocchio family:
/// pinocchio::Data holds nv³ tensors (second-order derivatives), ~0.9 GB at 300 DOF, too
/// much to rebuild for each of Google Benchmark's calls. The self-check (ABA against
/// M⁻¹ (τ − nle) by CRBA and Pinocchio's Cholesky) runs once, when the chain is built.
struct PinFixture {
  exodyn::Model em;
  pin::Model model;
  std::unique_ptr<pin::Data> data;
  PinState s;
  double check_residual = 0.0;
};

const PinFixture& pinocchioFixture(int n) {
  static std::map<int, std::unique_ptr<PinFixture>> cache;
  std::unique_ptr<PinFixture>& f = cache[n];
  if (!f) {
    f = std::make_unique<PinFixture>();
    f->em = exodyn_bench::makeChain(n);
    f->model = pinocchioChain(f->em);
    f->data = std::make_unique<pin::Data>(f->model);
    f->s = pinocchioState(f->model, f->em);
    pin::Data& data = *f->data;
    const Eigen::VectorXd qdd = pin::aba(f->model, data, f->s.q, f->s.v, f->s.tau);
    pin::crba(f->model, data, f->s.q);
    const Eigen::VectorXd nle = pin::nonLinearEffects(f->model, data, f->s.q, f->s.v);
    pin::cholesky::decompose(f->model, data);
    Eigen::VectorXd x = f->s.tau - nle;
    pin::cholesky::solve(f->model, data, x);
    f->check_residual = (x - qdd).norm() / (1.0 + qdd.norm());
  }
  return *f;
}

template <Op op>
void runPinocchio(benchmark::State& st) {
  const int n = static_cast<int>(st.range(0));
  const PinFixture& f = pinocchioFixture(n);
  if (!(f.check_residual < 1e-8)) {
    st.SkipWithError(("Pinocchio self-check (ABA vs CRBA) failed: " + std::to_string(f.check_residual)).c_str());
    return;
  }
  const pin::Model& model = f.model;
  pin::Data& data = *f.data;
  const PinState& s = f.s;
  Eigen::VectorXd x = s.tau;
  for (auto _ : st) {
    if constexpr (op == Op::PinAba) {
      benchmark::DoNotOptimize(pin::aba(model, data, s.q, s.v, s.tau, pin::Convention::LOCAL).data());
    } else if constexpr (op == Op::PinAbaWorld) {
      benchmark::DoNotOptimize(pin::aba(model, data, s.q, s.v, s.tau, pin::Convention::WORLD).data());
    } else if constexpr (op == Op::PinCrba) {
      benchmark::DoNotOptimize(pin::crba(model, data, s.q).data());
    } else if constexpr (op == Op::PinCrbaCholesky) {
      pin::crba(model, data, s.q);
      pin::cholesky::decompose(model, data);
      x = s.tau;
      pin::cholesky::solve(model, data, x);
      benchmark::DoNotOptimize(x.data());
    } else if constexpr (op == Op::PinAbaDerivatives) {
      pin::computeABADerivatives(model, data, s.q, s.v, s.tau);
      benchmark::DoNotOptimize(data.ddq_dq.data());
    } else {
      benchmark::DoNotOptimize(pin::rnea(model, data, s.q, s.v, s.a).data());
    }
    benchmark::ClobberMemory();
  }
  st.counters["dof"] = model.nv;
  st.SetComplexityN(n);
}

template <Op op>
void runExodyn(benchmark::State& st) {
  const int n = static_cast<int>(st.range(0));
  const exodyn::Model m = exodyn_bench::makeChain(n);
  exodyn::Data d(m);
  exodyn::DerivativeData dd(m);
  const exodyn_bench::State s = exodyn_bench::randomState(m);
  exodyn::forwardDynamicsRecursive(m, d, s.q, s.qd, s.Q);
  if (d.mass_factor_info != Eigen::Success) {
    st.SkipWithError("exodyn: forwardDynamicsRecursive failed at the benchmark state");
    return;
  }
  Eigen::VectorXd x = s.Q;
  for (auto _ : st) {
    if constexpr (op == Op::ExoFdRecursive) {
      benchmark::DoNotOptimize(exodyn::forwardDynamicsRecursive(m, d, s.q, s.qd, s.Q).data());
    } else if constexpr (op == Op::ExoFdDense) {
      benchmark::DoNotOptimize(exodyn::forwardDynamics(m, d, s.q, s.qd, s.Q).data());
    } else if constexpr (op == Op::ExoMass) {
      benchmark::DoNotOptimize(exodyn::massMatrix(m, d, s.q).data());
    } else if constexpr (op == Op::ExoMassLlt) {
      d.llt.compute(exodyn::massMatrix(m, d, s.q));
      x = s.Q;
      d.llt.solveInPlace(x);
      benchmark::DoNotOptimize(x.data());
    } else if constexpr (op == Op::ExoMassFactorSolve) {
      exodyn::computeFrames(m, d, s.q);
      benchmark::DoNotOptimize(exodyn::factorMass(m, d));
      exodyn::solveMass(m, d, s.Q, x);
      benchmark::DoNotOptimize(x.data());
    } else if constexpr (op == Op::ExoFdDerivatives) {
      benchmark::DoNotOptimize(exodyn::computeForwardDynamicsDerivatives(m, d, dd, s.q, s.qd, s.Q));
      benchmark::DoNotOptimize(dd.ddq_dq.data());
    } else if constexpr (op == Op::ExoFdDerivativesMinv) {
      benchmark::DoNotOptimize(exodyn::computeForwardDynamicsDerivatives(m, d, dd, s.q, s.qd, s.Q, true));
      benchmark::DoNotOptimize(dd.Minv.data());
    } else {
      benchmark::DoNotOptimize(exodyn::inverseDynamics(m, d, s.q, s.qd, s.qdd).data());
    }
    benchmark::ClobberMemory();
  }
  st.counters["dof"] = 3.0 * n;
  st.SetComplexityN(n);
}

struct Entry {
  const char* name;
  void (*fn)(benchmark::State&);
  benchmark::BigO complexity;
};
const Entry kEntries[] = {
    {"fd/pinocchio_aba", &runPinocchio<Op::PinAba>, benchmark::oN},
    {"fd/pinocchio_aba_world", &runPinocchio<Op::PinAbaWorld>, benchmark::oN},
    {"fd/exodyn_recursive", &runExodyn<Op::ExoFdRecursive>, benchmark::oN},
    {"fd/exodyn_dense", &runExodyn<Op::ExoFdDense>, benchmark::oNCubed},
    {"mass/pinocchio_crba", &runPinocchio<Op::PinCrba>, benchmark::oNSquared},
    {"mass/exodyn_massMatrix", &runExodyn<Op::ExoMass>, benchmark::oNSquared},
    {"mass_chol/pinocchio_crba_cholesky", &runPinocchio<Op::PinCrbaCholesky>, benchmark::oNSquared},
    {"mass_chol/exodyn_massMatrix_llt", &runExodyn<Op::ExoMassLlt>, benchmark::oNCubed},
    {"mass_chol/exodyn_factorMass_solveMass", &runExodyn<Op::ExoMassFactorSolve>, benchmark::oN},
    {"id/pinocchio_rnea", &runPinocchio<Op::PinRnea>, benchmark::oN},
    {"id/exodyn_inverseDynamics", &runExodyn<Op::ExoId>, benchmark::oN},
    {"fdd/pinocchio_aba_derivatives", &runPinocchio<Op::PinAbaDerivatives>, benchmark::oNSquared},
    {"fdd/exodyn_analytic", &runExodyn<Op::ExoFdDerivatives>, benchmark::oNSquared},
    {"fdd/exodyn_analytic_minv", &runExodyn<Op::ExoFdDerivativesMinv>, benchmark::oNSquared},
};

/// The AutoDiff route to ∂q̈/∂q, ∂q̈/∂q̇ (6n fixed-size derivatives: one registration per n).
template <int N>
void runExodynAutoDiff(benchmark::State& st) {
  const exodyn::Model m = exodyn_bench::makeChain(N);
  const exodyn_bench::State s = exodyn_bench::randomState(m);
  exodyn_bench::AutoDiffForward<6 * N> ad(m);
  Eigen::MatrixXd J(3 * N, 6 * N);
  for (auto _ : st) {
    benchmark::DoNotOptimize(ad.run(s.q, s.qd, s.Q, J).data());
    benchmark::ClobberMemory();
  }
  st.counters["dof"] = 3.0 * N;
}

/// Pairs (Pinocchio, exodyn) of the ratio table.
const char* const kPairs[][2] = {
    {"fd/pinocchio_aba", "fd/exodyn_recursive"},
    {"fd/pinocchio_aba_world", "fd/exodyn_recursive"},
    {"mass/pinocchio_crba", "mass/exodyn_massMatrix"},
    {"mass_chol/pinocchio_crba_cholesky", "mass_chol/exodyn_massMatrix_llt"},
    {"mass_chol/pinocchio_crba_cholesky", "mass_chol/exodyn_factorMass_solveMass"},
    {"id/pinocchio_rnea", "id/exodyn_inverseDynamics"},
    {"fdd/pinocchio_aba_derivatives", "fdd/exodyn_analytic"},
    {"fdd/pinocchio_aba_derivatives", "fdd/exodyn_analytic_minv"},
    {"fdd/exodyn_autodiff", "fdd/exodyn_analytic"},
};

/// The console reporter, keeping each case's real and CPU time per call [ns] for the ratio
/// tables (the median aggregate when there are repetitions, else the single run).
class CollectingReporter : public benchmark::ConsoleReporter {
 public:
  explicit CollectingReporter(OutputOptions opts) : ConsoleReporter(opts) {}
  std::map<std::string, double> real_ns, cpu_ns;

  void ReportRuns(const std::vector<Run>& runs) override {
    for (const Run& r : runs) {
      if (r.error_occurred || r.report_big_o || r.report_rms) continue;
      const std::string key = r.run_name.str();
      const double to_ns = 1e9 / benchmark::GetTimeUnitMultiplier(r.time_unit);
      const bool median = r.run_type == Run::RT_Aggregate && r.aggregate_name == "median";
      if (median || (r.run_type == Run::RT_Iteration && !from_median_[key])) {
        real_ns[key] = r.GetAdjustedRealTime() * to_ns;
        cpu_ns[key] = r.GetAdjustedCPUTime() * to_ns;
        if (median) from_median_[key] = true;
      }
    }
    ConsoleReporter::ReportRuns(runs);
  }

 private:
  std::map<std::string, bool> from_median_;
};

void printRatios(const std::map<std::string, double>& ns, const char* what) {
  std::printf("\nTime per call, Pinocchio %s / exodyn, %s time (> 1: exodyn is faster)\n",
              PINOCCHIO_VERSION, what);
  std::printf("%-70s", "Pinocchio / exodyn");
  for (int n : kSizes) std::printf("  n=%-3d(%4d dof)", n, 3 * n);
  std::printf("\n");
  for (const auto& pair : kPairs) {
    std::printf("%-70s", (std::string(pair[0]) + " / " + pair[1]).c_str());
    for (int n : kSizes) {
      const std::string suffix = "/n:" + std::to_string(n);
      const auto a = ns.find(pair[0] + suffix), b = ns.find(pair[1] + suffix);
      if (a == ns.end() || b == ns.end())
        std::printf("  %15s", "-");
      else
        std::printf("  %15.2f", a->second / b->second);
    }
    std::printf("\n");
  }
}

/// The value of a --benchmark_<name>=<value> argument, or "" (read before Initialize()
/// consumes them).
std::string flagValue(int argc, char** argv, const char* name) {
  const std::string prefix = std::string("--benchmark_") + name + "=";
  std::string v;
  for (int i = 1; i < argc; ++i)
    if (std::strncmp(argv[i], prefix.c_str(), prefix.size()) == 0) v = argv[i] + prefix.size();
  return v;
}

}  // namespace

int main(int argc, char** argv) {
  for (const Entry& e : kEntries) {
    auto* b = benchmark::RegisterBenchmark(e.name, e.fn);
    for (int n : kSizes) b->Arg(n);
    b->ArgName("n")->Complexity(e.complexity)->Unit(benchmark::kMicrosecond);
  }
  benchmark::RegisterBenchmark("fdd/exodyn_autodiff/n:1", &runExodynAutoDiff<1>)->Unit(benchmark::kMicrosecond);
  benchmark::RegisterBenchmark("fdd/exodyn_autodiff/n:3", &runExodynAutoDiff<3>)->Unit(benchmark::kMicrosecond);
  benchmark::RegisterBenchmark("fdd/exodyn_autodiff/n:12", &runExodynAutoDiff<12>)->Unit(benchmark::kMicrosecond);
  exodyn_bench::addBuildContext();
  benchmark::AddCustomContext("pinocchio", PINOCCHIO_VERSION " (header-only, same flags)");
  // The ratio table needs the console reporter; with another --benchmark_format, run plainly.
  const std::string format = flagValue(argc, argv, "format");
  const std::string color = flagValue(argc, argv, "color");
  const std::string tabular = flagValue(argc, argv, "counters_tabular");
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  if (!format.empty() && format != "console") {
    benchmark::RunSpecifiedBenchmarks();
  } else {
    const bool use_color = color.empty() || color == "auto" ? isatty(fileno(stdout)) != 0
                                                            : (color == "true" || color == "yes");
    int opts = use_color ? benchmark::ConsoleReporter::OO_Color : benchmark::ConsoleReporter::OO_None;
    if (tabular == "true" || tabular == "yes") opts |= benchmark::ConsoleReporter::OO_Tabular;
    CollectingReporter reporter(static_cast<benchmark::ConsoleReporter::OutputOptions>(opts));
    benchmark::RunSpecifiedBenchmarks(&reporter);
    printRatios(reporter.real_ns, "real");
    printRatios(reporter.cpu_ns, "CPU");
  }
  benchmark::Shutdown();
  return 0;
}
