// The closed-form terms against the independent SymPy oracle (tools/oracle/): M, each
// term of h, both energies and q̈, to 1e-10 relative, for every case in tests/data/oracle.
#include <catch2/catch.hpp>

#include <fstream>
#include <string>
#include <vector>

#include "test_data.hpp"
#include "test_support.hpp"

namespace {

const std::string kDir = std::string(EXODYN_TEST_DATA_DIR) + "/oracle/";

}  // namespace

TEST_CASE("oracle: the case index lists chains 1..6, trees and other gravity vectors", "[oracle]") {
  const auto names = exotest::caseNames(kDir);
  REQUIRE(names.size() >= 9);
  int trees = 0, chains = 0, other_g = 0;
  std::vector<bool> chain_len(7, false);
  for (const auto& name : names) {
    const YAML::Node c = YAML::LoadFile(kDir + name);
    const auto links = c["links"];
    bool chain = true;
    for (std::size_t i = 0; i < links.size(); ++i)
      chain = chain && links[i]["parent"].as<int>() == static_cast<int>(i) - 1;
    if (chain) {
      ++chains;
      if (links.size() <= 6) chain_len[links.size()] = true;
    } else {
      ++trees;
    }
    if (!(exotest::vec(c["g"]) - Eigen::Vector3d(0, 0, -9.81)).isZero(0)) ++other_g;
  }
  for (int n = 1; n <= 6; ++n) CHECK(chain_len[static_cast<std::size_t>(n)]);
  CHECK(trees >= 2);
  CHECK(other_g >= 1);
}

TEST_CASE("oracle: closed form matches SymPy's Lagrange equations to 1e-10", "[oracle]") {
  const double tol = 1e-10;
  for (const auto& name : exotest::caseNames(kDir)) {
    DYNAMIC_SECTION(name) {
      const YAML::Node c = YAML::LoadFile(kDir + name);
      exodyn::Model model;
      for (const auto& L : c["links"])
        model.addLink(exotest::makeLink(L["name"].as<std::string>(), L["parent"].as<int>(),
                                        L["mass"].as<double>(), L["inertia"].as<double>(),
                                        L["com_ratio"].as<double>(), L["rest_length"].as<double>(),
                                        L["stiffness"].as<double>(), L["damping"].as<double>()));
      model.setGravity(exotest::vec(c["g"]));
      REQUIRE(exodyn::validate(model).empty());
      exodyn::Data data(model);
      const Eigen::VectorXd q = exotest::vec(c["q"]), qd = exotest::vec(c["qd"]), Q = exotest::vec(c["Q"]);
      REQUIRE(q.size() == model.nq());

      const Eigen::MatrixXd M_ref = exotest::mat(c["M"]);
      INFO("M rel err " << exotest::relErr(exodyn::massMatrix(model, data, q), M_ref));
      CHECK(exotest::closeRel(exodyn::massMatrix(model, data, q), M_ref, tol));

      const struct {
        const char* key;
        Eigen::VectorXd value;
      } terms[] = {{"coriolis", exodyn::coriolis(model, data, q, qd)},
                   {"gravity", exodyn::gravity(model, data, q)},
                   {"elastic", exodyn::elastic(model, data, q)},
                   {"damping", exodyn::damping(model, data, qd)},
                   {"qdd", exodyn::forwardDynamics(model, data, q, qd, Q)}};
      for (const auto& t : terms) {
        const Eigen::VectorXd ref = exotest::vec(c[t.key]);
        INFO(t.key << " rel err " << exotest::relErr(t.value, ref));
        // A zero reference (e.g. coriolis at rest) must be matched to round-off absolutely.
        CHECK(exotest::closeRel(t.value, ref, tol, 1e-12));
      }
      // Inverse dynamics of the oracle's q̈ returns the oracle's Q.
      CHECK(exotest::closeRel(exodyn::inverseDynamics(model, data, q, qd, exotest::vec(c["qdd"])), Q, tol));
      CHECK(exodyn::kineticEnergy(model, data, q, qd) ==
            Approx(c["kinetic_energy"].as<double>()).epsilon(tol));
      CHECK(exodyn::potentialEnergy(model, data, q) ==
            Approx(c["potential_energy"].as<double>()).epsilon(tol));
    }
  }
}
