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
  bool has_M = false;        ///< M computed (EvalOptions::mass_matrix); else M is empty
  Eigen::MatrixXd M;
  Eigen::VectorXd M_diagonal;  ///< always: M's diagonal, O(n) (rule M3)
  Eigen::VectorXd coriolis, gravity, elastic, damping, Q, qdd;
  double kinetic_energy = 0, potential_energy = 0;
};

/// Up to this many links `eval` prints the dense M (and checks M by dense Cholesky, as
/// forwardDynamics); above, M is printed only with --mass-matrix (docs/config.md, "exosim eval").
constexpr int kEvalDenseLinks = 100;

struct EvalOptions {
  /// Form the dense 3n x 3n M, and compute qdd by its Cholesky factor (forwardDynamics).
  /// Otherwise everything is O(n): qdd by forwardDynamicsRecursive, only M's diagonal.
  bool mass_matrix = true;
};

/// The default for a model of n links: the dense M up to kEvalDenseLinks links.
inline EvalOptions evalOptionsFor(int n, bool force_mass_matrix = false) {
  return EvalOptions{force_mass_matrix || n <= kEvalDenseLinks};
}

/// Evaluates the terms with exodyn (computeAllTerms, forwardDynamics, kineticEnergy,
/// potentialEnergy). Reports into `diag`, and returns
/// nullopt, when the state admits no answer: a link vertical (cos psi = 0, where the mass
/// matrix is singular), M not positive definite, or any result not finite.
std::optional<EvalResult> evaluate(const Config& config, Diagnostics& diag,
                                   const EvalOptions& options = EvalOptions{});

/// The number of trajectory columns exosim run writes for this config (docs/config.md, "The
/// columns"): t, 6n coordinates and rates, 3n distal ends, the joint angles and rates when a
/// joint is not the chart's (4n), 5 energies, one column per actuator (estimated as declared).
std::size_t estimatedColumns(const Config& config);

/// Above this estimated size a run's output is worth a warning: 1 GiB.
constexpr double kLargeOutput = 1024.0 * 1024 * 1024;
/// Above this many estimated solver steps a run is worth a warning.
constexpr double kManySteps = 1e6;
/// Solver steps a period of the fastest axial oscillation takes, in the estimate.
constexpr double kStepsPerPeriod = 10;

/// What will surprise in a run of `config` (docs/config.md, "Warnings"), printed by
/// `exosim validate` and at the start of `exosim run`: an elastic link without stiffness
/// (a free slider), an axial oscillation so fast that the run takes millions of steps (the
/// estimate: kStepsPerPeriod steps a period up to t_end), an output of `output_bytes`
/// larger than kLargeOutput or `max_output`. Each a located message without the file name.
std::vector<std::string> runWarnings(const Config& config, const EvalResult& ev, double output_bytes,
                                     double output_rows, double max_output);

/// The JSON object of docs/config.md (one object, newline-terminated); "M" is null when
/// not computed.
std::string evalJson(const EvalResult& r);

}  // namespace exosim
