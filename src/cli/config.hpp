// exosim — the config file: YAML in, an exodyn model and its initial state out
// (docs/config.md). Every mistake is reported, each located: `file:line:col: key.path: msg`.
#pragma once

#include <Eigen/Core>

#include <optional>
#include <string>
#include <vector>

#include <exodyn/inputs.hpp>
#include <exodyn/model.hpp>

#include "diagnostics.hpp"
#include "key_path.hpp"

namespace exosim {

/// The schema version this exosim reads (`schema_version:` in the config).
constexpr int kSchemaVersion = 1;

/// A loaded, checked config: exodyn::validate(model) passes and the state is finite.
struct Config {
  std::string source;  ///< the file name as given (messages start with it)
  int schema_version = kSchemaVersion;
  exodyn::Model model;
  std::vector<std::string> names;  ///< link names, in list order (defaulted ones included)
  /// Initial state and generalized forces, 3n each, in exodyn's block order
  /// [phi_1..phi_n, psi_1..psi_n, l_1..l_n].
  Eigen::VectorXd q, qd, Q;
  /// Per link, what is applied to it, as exodyn's simulation takes it. In schema
  /// version 1 a `force` value is a plain number: a constant signal (Torque::open of
  /// Signal::constant for phi and psi, Signal::constant for axial); issue 3 adds the other
  /// kinds (sine, table, PD) and the length mode. Q holds their values at t = 0.
  std::vector<exodyn::LinkInputs> inputs;
  SourceMarks marks;  ///< where each key path came from

  int nlinks() const { return model.nlinks(); }
  /// "phi_1", ..., "psi_1", ..., "l_1", ... (links numbered from 1, block order).
  std::vector<std::string> coordinateNames() const;
  /// KeyPath of link i (0-based): links[i].
  static KeyPath linkPath(int i);
};

/// Options of a load; issue 4 adds `--set key.path=value` overrides here.
struct LoadOptions {};

struct LoadResult {
  std::optional<Config> config;  ///< set only if there is no error at all
  Diagnostics diagnostics;       ///< every error found
  bool ok() const { return config.has_value(); }
};

/// Parses and checks `text`, the contents of the file named `source`.
LoadResult loadConfig(const std::string& text, const std::string& source,
                      const LoadOptions& options = {});

/// Reads a whole file ("-" is standard input). On failure returns false and sets `error`
/// to "cannot read 'x.yaml': No such file or directory".
bool readTextFile(const std::string& path, std::string* text, std::string* error);

}  // namespace exosim
