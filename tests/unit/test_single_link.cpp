// The corrected single-link equations (8)–(10) of the seed paper, term by term
// (docs/model.md §10). Expected values are the printed equations with the known
// corrections applied — 2 l m n² l̇ ψ̇ (not φ̇) in (9), and in (10) the spring k (l − l0),
// the damper c l̇ and the sign convention Δl = l − l0 — written out here by hand.
#include <catch2/catch.hpp>

#include <cmath>

#include "test_support.hpp"

namespace {
struct Case {
  double m, I, n, l0, k, c;
  double phi, psi, l, phid, psid, ld;
  double g0;
};
}  // namespace

TEST_CASE("single link reproduces the corrected (8)-(10)", "[single_link]") {
  const Case cases[] = {
      {1.0, 1.0 / 48.0, 0.5, 0.5, 1e4, 2.0, 0.3, 0.4, 0.505, 0.7, -1.1, 0.05, 9.81},
      {7.0, 0.12, 0.43, 0.45, 1e5, 0.0, -2.0, -1.2, 0.451, 0.0, 0.5, 0.0, 9.81},
      {2.5, 0.0, 1.0, 0.8, 0.0, 10.0, 1.0, 1.3, 0.75, -3.0, 2.0, -0.4, 3.7},
  };
  for (const Case& c : cases) {
    exodyn::Model model;
    model.addLink(exotest::makeLink("AB", exodyn::kBase, c.m, c.I, c.n, c.l0, c.k, c.c));
    model.setGravity(Eigen::Vector3d(0, 0, -c.g0));
    exodyn::Data data(model);
    Eigen::Vector3d q(c.phi, c.psi, c.l), qd(c.phid, c.psid, c.ld);
    const double cp = std::cos(c.psi), sp = std::sin(c.psi);
    const double J = c.I + c.l * c.l * c.m * c.n * c.n;  // I + l² m n²
    const double mn2 = c.m * c.n * c.n;

    const Eigen::MatrixXd M = exodyn::massMatrix(model, data, q);
    Eigen::Matrix3d M_ref = Eigen::Vector3d(J * cp * cp, J, mn2).asDiagonal();
    CHECK(exotest::closeRel(M, M_ref, 1e-14));

    // (8): 2 l m n² cos²ψ l̇ φ̇ − 2 (I + l² m n²) cos ψ sin ψ φ̇ ψ̇
    // (9): (I + l² m n²) cos ψ sin ψ φ̇² + 2 l m n² l̇ ψ̇      (corrected: ψ̇, not φ̇)
    // (10): −l m n² cos²ψ φ̇² − l m n² ψ̇²
    const Eigen::Vector3d C_ref(
        2 * c.l * mn2 * cp * cp * c.ld * c.phid - 2 * J * cp * sp * c.phid * c.psid,
        J * cp * sp * c.phid * c.phid + 2 * c.l * mn2 * c.ld * c.psid,
        -c.l * mn2 * cp * cp * c.phid * c.phid - c.l * mn2 * c.psid * c.psid);
    const Eigen::VectorXd C = exodyn::coriolis(model, data, q, qd);
    CHECK(exotest::closeRel(C, C_ref, 1e-14));

    // Gravity: g l m n cos ψ in (9), g m n sin ψ in (10).
    const Eigen::Vector3d G_ref(0, c.g0 * c.l * c.m * c.n * cp, c.g0 * c.m * c.n * sp);
    CHECK(exotest::closeRel(exodyn::gravity(model, data, q), G_ref, 1e-14));
    // Spring and damper in (10): k (l − l0) (extension positive), c l̇.
    CHECK(exotest::closeRel(exodyn::elastic(model, data, q),
                            Eigen::Vector3d(0, 0, c.k * (c.l - c.l0)), 1e-14, 1e-300));
    CHECK(exotest::closeRel(exodyn::damping(model, data, qd), Eigen::Vector3d(0, 0, c.c * c.ld),
                            1e-14, 1e-300));
    // The 1-link kinetic energy (7).
    const double T_ref = 0.5 * (mn2 * c.ld * c.ld + mn2 * c.l * c.l * (cp * cp * c.phid * c.phid + c.psid * c.psid) +
                                c.I * (cp * cp * c.phid * c.phid + c.psid * c.psid));
    CHECK(exodyn::kineticEnergy(model, data, q, qd) == Approx(T_ref).epsilon(1e-14));
  }
}

TEST_CASE("the seed's printed (9) is wrong: l-dot phi-dot does not appear", "[single_link]") {
  // A state with ψ̇ = 0 but φ̇, l̇ ≠ 0: the printed 2 l m n² l̇ φ̇ term would be nonzero,
  // the derived ψ row has only the centrifugal (I + l² m n²) cos ψ sin ψ φ̇².
  exodyn::Model model;
  model.addLink(exotest::makeLink("AB", exodyn::kBase, 1.0, 0.02, 0.5, 0.5));
  exodyn::Data data(model);
  const double psi = 0.0;  // sin ψ = 0 kills the centrifugal part too
  const Eigen::Vector3d q(0.2, psi, 0.5), qd(1.5, 0.0, 0.3);
  CHECK(std::abs(exodyn::coriolis(model, data, q, qd)[1]) < 1e-15);
}
