// BDF's matrix-free Newton–Krylov solver (docs/simulation.md §5.4, sim/krylov.hpp): the
// O(n) preconditioner against the dense matrix it stands for, and runs with the Krylov
// solver against runs with the dense one. (The reference trajectories with linear_solver
// krylov forced are in test_sim_trajectories.cpp.)
#include <catch2/catch.hpp>

#include <Eigen/Dense>

#include <random>
#include <vector>

#include "exodyn/sim/simulator.hpp"
#include "test_support.hpp"

using exodyn::LengthMode;
using exodyn::Signal;
using exodyn::Torque;
using exodyn::sim::SimulationOptions;
using LS = exodyn::sim::SimulationOptions::LinearSolver;

namespace {

/// Inputs with PD torques on every angle (gains kp, kd: diagonal stiffness on φ, ψ) and
/// every `imposed_every`-th link prescribed (0: none).
std::vector<exodyn::LinkInputs> pdInputs(int n, int imposed_every, LengthMode mode = LengthMode::Prescribed) {
  std::vector<exodyn::LinkInputs> in(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    auto& li = in[static_cast<std::size_t>(i)];
    li.torque_phi = Torque::pd(Signal::constant(0.3), 40.0 + i, 3.0);
    li.torque_psi = Torque::pd(Signal::sine(0.1, 0.2, 2.0, 0.0), 30.0, 2.0 + 0.5 * i);
    if (imposed_every && i % imposed_every == 0) {
      li.length_mode = mode;
      li.delta_length = Signal::sine(0.0, 0.01, 5.0, 0.1 * i);
    }
  }
  return in;
}

}  // namespace

TEST_CASE("krylov: the O(n) preconditioner inverts the dense I - gamma J of the springs and PD gains",
          "[simulation][krylov]") {
  // P = [[I, −γI], [γ M_ff⁻¹ K, I + γ M_ff⁻¹ C]] built densely from massMatrix (M1–M9), K and
  // C the diagonal gains of the free coordinates; P⁻¹ (P v) must give v back.
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (const auto& parents : {std::vector<int>{-1, 0, 1}, std::vector<int>{-1, 0, 1, 0, 3, 4},
                              std::vector<int>{-1, 0, 1, -1, 3, 4}, exotest::chainParents(12)}) {
    const int n = static_cast<int>(parents.size());
    for (int imposed_every : {0, 2, 1}) {
      for (LengthMode mode : {LengthMode::Prescribed, LengthMode::Rigid}) {
        if (imposed_every == 0 && mode == LengthMode::Rigid) continue;
        const auto model = exotest::makeModel(parents, 21);
        exodyn::sim::SimulationSystem sys(model, pdInputs(n, imposed_every, mode));
        const auto s = exotest::randomState(model, 22);
        const int nf = sys.nfree(), ns = sys.nstate();
        std::vector<double> y(static_cast<std::size_t>(ns));
        sys.packState(s.q, s.qd, y.data());
        const double t = 0.37;
        for (double gamma : {1e-4, 3e-3}) {
          exodyn::sim::AxialPreconditioner P(sys);
          REQUIRE(P.setup(t, y.data(), gamma));
          // The dense matrix, independently: M at the full q of (t, y).
          sys.expand(t, y.data());
          const exodyn::Model& m = sys.model();
          exodyn::Data d(m);
          exodyn::massMatrix(m, d, sys.q());
          Eigen::MatrixXd Mff(nf, nf);
          Eigen::VectorXd K = Eigen::VectorXd::Zero(nf), C = Eigen::VectorXd::Zero(nf);
          const auto& fc = sys.freeCoordinates();
          for (int a = 0; a < nf; ++a) {
            for (int b = 0; b < nf; ++b) Mff(a, b) = d.M(fc[a], fc[b]);
            const int r = fc[a];
            for (int i = 0; i < n; ++i) {
              const auto& in = sys.inputs()[static_cast<std::size_t>(i)];
              if (r == m.idxPhi(i)) K[a] = in.torque_phi.kp, C[a] = in.torque_phi.kd;
              if (r == m.idxPsi(i)) K[a] = in.torque_psi.kp, C[a] = in.torque_psi.kd;
              if (r == m.idxLength(i)) K[a] = m.link(i).stiffness, C[a] = m.link(i).damping;
            }
          }
          const Eigen::MatrixXd Minv = Mff.inverse();
          Eigen::MatrixXd A = Eigen::MatrixXd::Identity(ns, ns);
          A.topRightCorner(nf, nf) = -gamma * Eigen::MatrixXd::Identity(nf, nf);
          A.bottomLeftCorner(nf, nf) = gamma * Minv * K.asDiagonal();
          A.bottomRightCorner(nf, nf) += gamma * Minv * C.asDiagonal();
          Eigen::VectorXd v(ns);
          for (int k = 0; k < ns; ++k) v[k] = u(rng);
          const Eigen::VectorXd r = A * v;
          // Solve at the setup's γ, and at another (the preconditioner refactors).
          for (double g : {gamma, 2.0 * gamma}) {
            Eigen::VectorXd z(ns), want = v;
            if (g != gamma) {
              Eigen::MatrixXd Ag = A;
              Ag.topRightCorner(nf, nf) *= 2.0;
              Ag.bottomLeftCorner(nf, nf) = g * Minv * K.asDiagonal();
              Ag.bottomRightCorner(nf, nf) = Eigen::MatrixXd::Identity(nf, nf) + g * Minv * C.asDiagonal();
              want = Ag.partialPivLu().solve(r);
            }
            REQUIRE(P.solve(r.data(), z.data(), g));
            const double err = (z - want).norm() / want.norm();
            INFO(n << " links, imposed every " << imposed_every << (mode == LengthMode::Rigid ? " (rigid)" : "")
                   << ", gamma " << g << ": rel err " << err);
            // Imposed lengths enter as a penalty (relative 1e-4 of the pivot): exact otherwise.
            CHECK(err <= (imposed_every ? 1e-4 : 1e-10));
          }
        }
      }
    }
  }
}

TEST_CASE("krylov: BDF runs with the Krylov and the dense solver agree to the tolerance",
          "[simulation][krylov]") {
  // A 12-link chain with stiff springs (k = 1e4..1e5) and a tree with PD torques and some
  // imposed lengths: the same trajectory to a small multiple of the tolerance, and the
  // preconditioner keeping GMRES at about one iteration per Newton iteration.
  struct Case {
    std::vector<int> parents;
    int imposed_every;
  };
  for (const Case& c : {Case{exotest::chainParents(12), 0}, Case{{-1, 0, 1, 0, 3, 4}, 3}}) {
    auto model = exotest::makeModel(c.parents, 3);
    const int n = model.nlinks();
    for (int i = 0; i < n; ++i) {
      exodyn::Link L = model.link(i);
      L.stiffness = 1e4 * (1 + 3 * (i % 4));  // 1e4 … 1e5 N/m: stiff
      model.setLink(i, L);
    }
    const auto in = pdInputs(n, c.imposed_every);
    auto s = exotest::randomState(model, 4);
    s.qd *= 0.3;
    for (int i = 0; i < n; ++i) {
      s.q[model.idxPsi(i)] *= 0.3;
      s.q[model.idxLength(i)] = 1.002 * model.link(i).rest_length;
      s.qd[model.idxLength(i)] = 0.0;
    }
    SimulationOptions o;
    o.t_end = 0.3;
    o.dt_out = 0.05;
    o.rtol = 1e-10;
    o.atol = 1e-12;
    o.method = SimulationOptions::Method::BDF;
    std::vector<Eigen::VectorXd> q[2];
    exodyn::sim::SimulationResult res[2];
    for (int k = 0; k < 2; ++k) {
      o.linear_solver = k == 0 ? LS::Dense : LS::Krylov;
      exodyn::sim::Simulator sim(model, in, o);
      res[k] = sim.run(s.q, s.qd, [&](const exodyn::sim::SimulationSample& smp) {
        q[k].push_back(smp.system.q());
        return true;
      });
      INFO(res[k].flag_name << ": " << res[k].message);
      REQUIRE(res[k].ok());
      CHECK(res[k].stats.linear_solver == o.linear_solver);
    }
    REQUIRE(q[0].size() == q[1].size());
    double worst = 0.0;
    for (std::size_t j = 0; j < q[0].size(); ++j) worst = std::max(worst, (q[0][j] - q[1][j]).lpNorm<Eigen::Infinity>());
    const auto& st = res[1].stats;
    INFO(n << " links: max |q_dense - q_krylov| " << worst << "; krylov steps " << st.steps << ", newton "
           << st.nonlin_iters << ", gmres " << st.lin_iters << ", psetups " << st.prec_evals << "; dense steps "
           << res[0].stats.steps);
    CHECK(worst <= 1e-8);  // rtol 1e-10: 2e-10 and 2e-11 measured
    CHECK(st.jac_evals == 0);
    CHECK(st.prec_evals > 0);
    CHECK(st.jtimes_evals == st.lin_iters);
    CHECK(st.lin_iters <= 2 * st.nonlin_iters);
  }
}

TEST_CASE("krylov: linear_solver names and auto's rule", "[simulation][krylov]") {
  for (LS ls : {LS::Dense, LS::Krylov, LS::Auto}) {
    LS back = ls == LS::Dense ? LS::Krylov : LS::Dense;
    REQUIRE(exodyn::sim::linearSolverFromName(exodyn::sim::linearSolverName(ls), &back));
    CHECK(back == ls);
  }
  LS keep = LS::Krylov;
  CHECK_FALSE(exodyn::sim::linearSolverFromName("gmres", &keep));
  CHECK(keep == LS::Krylov);
  SimulationOptions o;
  CHECK(o.linear_solver == LS::Auto);
  CHECK(exodyn::sim::chooseLinearSolver(o, exodyn::sim::kAutoKrylovStates - 1) == LS::Dense);
  CHECK(exodyn::sim::chooseLinearSolver(o, exodyn::sim::kAutoKrylovStates) == LS::Krylov);
  o.linear_solver = LS::Dense;
  CHECK(exodyn::sim::chooseLinearSolver(o, 100000) == LS::Dense);
  // Adams and ERK solve no linear system: they report dense, whatever was asked.
  const auto model = exotest::makeModel(exotest::chainParents(12), 3);
  auto s = exotest::randomState(model, 4);
  for (int i = 0; i < model.nlinks(); ++i) s.q[model.idxPsi(i)] *= 0.3;
  for (auto method : {SimulationOptions::Method::Adams, SimulationOptions::Method::ERK}) {
    SimulationOptions a;
    a.t_end = 0.01;
    a.method = method;
    a.linear_solver = LS::Krylov;
    exodyn::sim::Simulator sim(model, std::vector<exodyn::LinkInputs>(12), a);
    const auto r = sim.run(s.q, s.qd, nullptr);
    REQUIRE(r.ok());
    CHECK(r.stats.linear_solver == LS::Dense);
    CHECK(r.stats.lin_iters == 0);
  }
}
