// exosim — the config file: YAML in, an exodyn model and its initial state out
// (docs/config.md). Every mistake is reported, each located: `file:line:col: key.path: msg`.
#pragma once

#include <Eigen/Core>

#include <iosfwd>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <exodyn/inputs.hpp>
#include <exodyn/inverse_motion.hpp>
#include <exodyn/joints.hpp>
#include <exodyn/model.hpp>
#include <exodyn/sim/options.hpp>

#include "diagnostics.hpp"
#include "key_path.hpp"

namespace exosim {

/// The schema version this exosim reads (`schema_version:` in the config).
constexpr int kSchemaVersion = 1;

/// Where a `table` signal's values came from (for `--print-config`, which names the file).
struct TableSource {
  std::string file;    ///< the file as exosim opened it, made absolute
  double scale = 1.0;  ///< the factor applied to its values (`scale` times pi/180 for a
                       ///< PD reference under `angles: deg`)
};

/// A loaded, checked config: exodyn::validate(model) passes and the state is finite.
struct Config {
  std::string source;  ///< the file name as given (messages start with it)
  int schema_version = kSchemaVersion;
  exodyn::Model model;
  std::vector<std::string> names;  ///< link names, in list order (defaulted ones included)
  /// Initial state and generalized forces, 3n each, in exodyn's block order
  /// [phi_1..phi_n, psi_1..psi_n, l_1..l_n]. A prescribed link's length and length rate
  /// are l0 + delta(0) and delta'(0).
  Eigen::VectorXd q, qd, Q;
  /// Per link, what is applied to it, as exodyn's simulation takes it: each `force` value
  /// (a number: a constant; or a sine, a table, a PD motor) and the `length` mode with its
  /// delta(t). Q holds their values at t = 0 (for a PD motor, at the initial state).
  std::vector<exodyn::LinkInputs> inputs;
  /// The `simulation:` block (docs/config.md), read by `exosim run` and checked by every
  /// command: exodyn's own options (SUNDIALS-free header), the defaults of docs/config.md
  /// where a key is not given, t_start 0. atol_vector has one entry per stateNames().
  exodyn::sim::SimulationOptions simulation;
  bool simulation_given = false;  ///< the config has a `simulation` block
  bool has_t_end = false;         ///< simulation.t_end is given (required by `run`)
  /// The table signals, by the key path of the signal (`links[0].force.phi`,
  /// `links[1].force.psi.pd.reference`, `links[2].length.delta`).
  std::map<std::string, TableSource> tables;
  bool angles_in_degrees = false;  ///< `angles: deg` (every angle above is in rad anyway)
  /// The links' joints (`joint`, docs/config.md; the chart joint where none is given), with
  /// the base frame set to `chart` (docs/model.md §12).
  exodyn::Joints joints;
  bool joints_given = false;  ///< some link has a `joint`: run writes the joint-angle columns
  /// `external_forces`, in list order, their components in the user's world (frame = chart).
  std::vector<exodyn::ExternalForce> external_forces;
  /// C: a vector's coordinates in the user's world (the frame of gravity, joint axes of the
  /// roots, external forces and the x, y, z outputs) to the angle chart's frame, in which
  /// phi and psi are measured and the model is built: v_chart = C v_world. The identity
  /// unless `chart` is given. model's gravity is C times the config's `gravity`.
  Eigen::Matrix3d chart = Eigen::Matrix3d::Identity();
  bool chart_given = false;
  bool initial_in_joint_angles = false;  ///< the initial angles were given as `theta`
  /// The actuators the config declares (force.phi, force.psi, force.axial keys, prescribed
  /// lengths, joint motors), in exosim run's column order: `exosim inverse` solves for them.
  std::vector<exodyn::MotionActuator> actuators;
  SourceMarks marks;  ///< where each key path came from (a --set value: its origin)

  int nlinks() const { return model.nlinks(); }
  /// "phi_1", ..., "psi_1", ..., "l_1", ... (links numbered from 1, block order).
  std::vector<std::string> coordinateNames() const;
  /// The state components of a simulation, in the order of docs/simulation.md 1:
  /// phi_1.., psi_1.., l_i of each elastic link, then the same d-prefixed (dphi_1, ...).
  std::vector<std::string> stateNames() const;
  /// "link 2 'shank'" for the 0-based link i (exodyn::linkLabel with its name).
  std::string linkLabel(int i) const;
  /// KeyPath of link i (0-based): links[i].
  static KeyPath linkPath(int i);
};

/// Options of a load.
struct LoadOptions {
  /// The directory that relative table file names are read from. Empty: the directory of
  /// `source` (the current directory for a bare file name or "<stdin>").
  std::string base_dir;
  /// `--set key.path=value` overrides, applied in order to the parsed YAML before it is
  /// checked (docs/config.md, "Overrides").
  std::vector<std::string> overrides;
};

struct LoadResult {
  std::optional<Config> config;  ///< set only if there is no error at all
  Diagnostics diagnostics;       ///< every error found
  bool ok() const { return config.has_value(); }
};

/// Parses and checks `text`, the contents of the file named `source`. Reads the CSV files
/// of `table` signals (their errors are located in them, docs/config.md "Tables").
LoadResult loadConfig(const std::string& text, const std::string& source,
                      const LoadOptions& options = {});

/// A config's text parsed once: the YAML read, its merge keys resolved and (for loads with
/// --set) each shared value given a place of its own, with what that reported. Loading it
/// with options gives exactly what loadConfig(text, source, options) gives, without
/// parsing the text again: exosim sweep loads its base config once per run, each with the
/// run's overrides (docs/sweep.md, "Performance"). Immutable and cheap to copy; loads from
/// one object may run on several threads at once.
class ParsedConfig {
 public:
  ParsedConfig(const std::string& text, const std::string& source);
  const std::string& source() const;
  struct Parsed;  ///< config.cpp

 private:
  friend LoadResult loadConfig(const ParsedConfig& parsed, const LoadOptions& options);
  std::shared_ptr<const Parsed> parsed_;
};

/// Loads a parsed config (above); the tree is copied before the overrides change it.
LoadResult loadConfig(const ParsedConfig& parsed, const LoadOptions& options = {});

/// Checks that `text` can be YAML text before yaml-cpp reads it (which would report binary
/// garbage as odd syntax): at its first NUL byte or invalid UTF-8, reports "not a YAML text
/// file: a NUL byte (a binary file?)" or "...: invalid UTF-8 (byte 0xe9; ...)" into `diag`,
/// located, and returns false. For configs and study files (sweep_study.cpp).
bool checkYamlText(const std::string& text, Diagnostics& diag);

/// What `exosim run` needs beyond a loadable config: simulation.t_end. If it is missing,
/// prints the located error to `err` and returns false (simulation_block.cpp, with the
/// other checks of the `simulation:` block; the option ranges are exodyn's).
bool checkRunSettings(const Config& cfg, std::ostream& err);

/// Reads a whole file ("-" is standard input). On failure returns false and sets `error`
/// to "cannot read 'x.yaml': No such file or directory".
/// With `max_bytes` > 0 a longer file (or input) is refused: "cannot read 'x.yaml': more
/// than 16 MiB, the most a config file may have".
bool readTextFile(const std::string& path, std::string* text, std::string* error, std::size_t max_bytes = 0,
                  const char* what_kind = "a file");

/// The size cap of a config file (docs/config.md, "Limits"): 16 MiB, far above any model
/// (a 10,000-link config is about 2 MiB) and far below what fills memory when parsed.
constexpr std::size_t kMaxConfigFileSize = std::size_t{16} << 20;

}  // namespace exosim
