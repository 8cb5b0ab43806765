// exosim — `exosim eval`: the terms of M(q) q̈ + h(q, q̇) = Q at a config's initial state
// (docs/config.md, "exosim eval").
#pragma once

#include <Eigen/Core>

#include <optional>
#include <string>
#include <vector>

#include "config.hpp"
#include "diagnostics.hpp"

namespace exosim {

/// Everything `eval` prints; vectors in exodyn's block order [phi..., psi..., l...].
struct EvalResult {
  int n = 0;
  std::vector<std::string> coordinates;
  Eigen::VectorXd q, qd;
  Eigen::MatrixXd M;
  Eigen::VectorXd coriolis, gravity, elastic, damping, Q, qdd;
  double kinetic_energy = 0, potential_energy = 0;
};

/// Evaluates the terms with exodyn (computeAllTerms, forwardDynamics, kineticEnergy,
/// potentialEnergy). Reports into `diag`, and returns
/// nullopt, when the state admits no answer: a link vertical (cos psi = 0, where the mass
/// matrix is singular), M not positive definite, or any result not finite.
std::optional<EvalResult> evaluate(const Config& config, Diagnostics& diag);

/// The JSON object of docs/config.md (one object, newline-terminated).
std::string evalJson(const EvalResult& r);

}  // namespace exosim
