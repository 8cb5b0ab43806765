// exosim — `exosim run --sensitivity KEY`: config key paths to the parameters of a forward
// sensitivity run (exodyn::sim::Sensitivity, docs/simulation.md §8), their trajectory
// columns and the summary's "sensitivities" member (docs/config.md, "Sensitivities").
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <exodyn/sim/sensitivity.hpp>

#include "config.hpp"

namespace exosim {

/// A parameter named by a config key path, and d(internal value)/d(config value): pi/180
/// for an angle under `angles: deg`, else 1.
struct SensitivityKey {
  exodyn::sim::SensitivityParameter parameter;
  double scale = 1.0;
};

/// The parameter that `key` (a `--set` key path, docs/config.md) names in `cfg`; nullopt
/// with `error` set ("links[5].mass: the config has 3 links (links[0] to links[2])") if it
/// names none that a sensitivity run supports.
std::optional<SensitivityKey> sensitivityKey(const Config& cfg, const std::string& key, std::string* error);

/// The columns d(c)/d(KEY) for each coordinate c, then d(dc)/d(KEY) for each rate, per key
/// in order.
std::vector<std::string> sensitivityColumns(const Config& cfg, const std::vector<SensitivityKey>& keys);

/// Appends one sample's values of sensitivityColumns() to `v`.
void appendSensitivityValues(const exodyn::sim::Sensitivity& s, const std::vector<SensitivityKey>& keys,
                             std::vector<double>& v);

/// The summary's "sensitivities" member: the keys, d(work_in)/dp, per actuator
/// d(positive_work)/dp and d(negative_work)/dp, and d(x)/dp of the final state.
std::string sensitivitySummaryJson(const Config& cfg, const exodyn::sim::Sensitivity& s,
                                   const std::vector<SensitivityKey>& keys,
                                   const std::vector<exodyn::sim::Actuator>& actuators,
                                   const Eigen::MatrixXd& final_dq, const Eigen::MatrixXd& final_dqd);

}  // namespace exosim
