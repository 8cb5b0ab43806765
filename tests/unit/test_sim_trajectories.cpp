// The simulator against reference trajectories integrated independently: the SymPy
// oracle's equations integrated by SciPy's DOP853 at 1e-13 (tools/oracle/gen_trajectories.py,
// data in tests/data/trajectories). Every sample must agree to 1e-7: q, q̇, and the axial
// forces F_i of prescribed links (relative to their magnitude), energies too.
#include <catch2/catch.hpp>

#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include "exodyn/sim/simulator.hpp"
#include "test_data.hpp"
#include "test_support.hpp"

namespace {

const std::string kDir = std::string(EXODYN_TEST_DATA_DIR) + "/trajectories/";

exodyn::Signal signal(const YAML::Node& s) {
  const auto kind = s["kind"].as<std::string>();
  if (kind == "constant") return exodyn::Signal::constant(s["value"].as<double>());
  REQUIRE(kind == "sine");
  return exodyn::Signal::sine(s["offset"].as<double>(), s["amplitude"].as<double>(),
                              s["omega"].as<double>(), s["phase"].as<double>());
}

exodyn::Torque torque(const YAML::Node& s) {
  if (s["kind"].as<std::string>() == "pd")
    return exodyn::Torque::pd(signal(s["reference"]), s["kp"].as<double>(), s["kd"].as<double>());
  return exodyn::Torque::open(signal(s));
}


}  // namespace

TEST_CASE("trajectories: reference cases cover springs, forcing and prescribed lengths",
          "[simulation][trajectories]") {
  const auto names = exotest::caseNames(kDir);
  for (const char* required : {"free_springs_2link.json", "forced_2link.json", "prescribed_3link.json"})
    CHECK(std::find(names.begin(), names.end(), required) != names.end());
}

TEST_CASE("trajectories: every method matches DOP853 references to 1e-7 at every sample",
          "[simulation][trajectories]") {
  using Method = exodyn::sim::SimulationOptions::Method;
  using LS = exodyn::sim::SimulationOptions::LinearSolver;
  struct Run {
    Method method;
    int order;
    const char* label;
    LS linear_solver = LS::Auto;
  };
  // bdf_krylov: BDF's matrix-free Newton–Krylov solver forced on these small systems (auto
  // picks dense below 60 states, docs/simulation.md §5.4).
  const Run runs[] = {{Method::BDF, 5, "bdf"}, {Method::BDF, 5, "bdf_krylov", LS::Krylov},
                      {Method::Adams, 5, "adams"}, {Method::ERK, 5, "erk5"},
                      {Method::ERK, 8, "erk8"}, {Method::Auto, 5, "auto"}};
  for (const auto& name : exotest::caseNames(kDir))
  for (const Run& run : runs) {
    DYNAMIC_SECTION(name << " " << run.label) {
      const YAML::Node c = YAML::LoadFile(kDir + name);
      exodyn::Model model;
      std::vector<exodyn::LinkInputs> inputs;
      for (const auto& L : c["links"]) {
        model.addLink(exotest::makeLink(L["name"].as<std::string>(), L["parent"].as<int>(),
                                        L["mass"].as<double>(), L["inertia"].as<double>(),
                                        L["com_ratio"].as<double>(), L["rest_length"].as<double>(),
                                        L["stiffness"].as<double>(), L["damping"].as<double>()));
        const auto in = L["inputs"];
        exodyn::LinkInputs li;
        li.torque_phi = torque(in["torque_phi"]);
        li.torque_psi = torque(in["torque_psi"]);
        li.length_mode = in["length_mode"].as<std::string>() == "prescribed"
                             ? exodyn::LengthMode::Prescribed
                             : exodyn::LengthMode::Elastic;
        li.axial_force = signal(in["axial_force"]);
        li.delta_length = signal(in["delta_length"]);
        inputs.push_back(li);
      }
      model.setGravity(exotest::vec(c["g"]));
      REQUIRE(exodyn::validate(model).empty());

      exodyn::sim::SimulationOptions o;
      o.t_end = c["t_end"].as<double>();
      o.dt_out = c["dt_out"].as<double>();
      o.rtol = 1e-12;
      o.atol = 1e-13;
      o.method = run.method;
      o.order = run.order;
      o.linear_solver = run.linear_solver;
      exodyn::sim::Simulator sim(model, inputs, o);
      const auto S = c["samples"];
      const auto n_samples = S["t"].size();
      std::size_t k = 0;
      double worst_q = 0, worst_qd = 0, worst_F = 0, worst_E = 0;
      const auto r = sim.run(exotest::vec(c["q0"]), exotest::vec(c["qd0"]), [&](const exodyn::sim::SimulationSample& s) {
        REQUIRE(k < n_samples);
        CHECK(s.t == Approx(S["t"][k].as<double>()).margin(1e-12));
        const Eigen::VectorXd q = exotest::vec(S["q"][k]), qd = exotest::vec(S["qd"][k]);
        worst_q = std::max(worst_q, (s.system.q() - q).lpNorm<Eigen::Infinity>());
        worst_qd = std::max(worst_qd, (s.system.qd() - qd).lpNorm<Eigen::Infinity>() /
                                          std::max(1.0, qd.lpNorm<Eigen::Infinity>()));
        const Eigen::VectorXd F = exotest::vec(S["F_prescribed"][k]);
        const auto& acts = s.system.actuators();
        Eigen::Index j = 0;
        for (std::size_t a = 0; a < acts.size(); ++a)
          if (acts[a].kind == exodyn::sim::Actuator::Kind::PrescribedLength) {
            REQUIRE(j < F.size());
            worst_F = std::max(worst_F, std::abs(s.system.actuatorForces()[static_cast<Eigen::Index>(a)] - F[j]) /
                                            std::max(1.0, std::abs(F[j])));
            ++j;
          }
        CHECK(j == F.size());
        const double E_ref = S["T"][k].as<double>() + S["V"][k].as<double>();
        worst_E = std::max(worst_E, std::abs(s.E - E_ref) / std::max(1.0, std::abs(E_ref)));
        ++k;
        return true;
      });
      INFO(r.message);
      REQUIRE(r.ok());
      CHECK(k == n_samples);
      if (run.linear_solver == LS::Krylov) CHECK(r.stats.linear_solver == LS::Krylov);
      INFO(name << " " << run.label << ": max |dq| " << worst_q << ", max |dqd| (rel) " << worst_qd << ", max |dF| (rel) "
                << worst_F << ", max |dE| (rel) " << worst_E << ", steps " << r.stats.steps);
      CHECK(worst_q <= 1e-7);
      CHECK(worst_qd <= 1e-7);
      CHECK(worst_F <= 1e-7);
      CHECK(worst_E <= 1e-7);
      WARN(name << " " << run.label << " (ran " << exodyn::sim::integrationMethodName(r.stats.method)
                << "): max |dq| " << worst_q << ", |dqd| " << worst_qd << ", |dF| " << worst_F
                << ", steps " << r.stats.steps << ", rhs " << r.stats.rhs_evals);
    }
  }
}
