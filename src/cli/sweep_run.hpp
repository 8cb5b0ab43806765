// exosim sweep — the runs of a study (docs/sweep.md): the study checked against its base
// config, one design point run (exosim run's code: run_core.hpp) into a row of metrics, and
// the engine of `exosim sweep` — a thread pool over the pending points, the append-only
// journal in the output directory, resuming, the final table written atomically — and
// `--merge`. Shared by `exosim sweep` (sweep_command.cpp) and the Python package's
// exodyn.sweep (python/). Library exosim_run.
#pragma once

#include <csignal>
#include <functional>
#include <iosfwd>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "config.hpp"
#include "sweep_study.hpp"

namespace exosim {

/// One metric column and how it is computed (docs/sweep.md, "Metrics").
struct SweepMetric {
  enum class Kind {
    WorkIn, Dissipated, EnergyResidual, TFinal, Steps, RhsEvals,  // the summary's numbers
    PositiveWork, NegativeWork, PeakPower,                         // per actuator (`target`)
    Final, Max, Min, Peak,                                         // per trajectory column (`target`)
    // the study's inverse dynamics (`inverse`): inverse_core's sizing, per actuator (`target`)
    InvPeak, InvPeakSpeed, InvPeakPower, InvRms, InvPositiveWork, InvNegativeWork,
    InvMaxResidual, InvMaxGeneralizedForce  // of the whole motion
  } kind;
  std::string column;  ///< the table's column name ("positive_work.M_phi_1")
  std::string target;  ///< the actuator or trajectory column it is of ("" for the summary's)
};

/// What one run gave.
struct SweepOutcome {
  std::string status;   ///< completed, singular, failed, invalid (the config refused the values), stopped
  std::string message;  ///< "" when completed; one line
  double wall_time = 0.0;        ///< s: loading the config, the run, the metrics
  std::vector<double> metrics;   ///< one per metric column; NaN when the run has no such value
  bool recorded() const { return status != "stopped"; }  ///< a stopped run is not a result
};

/// A study checked against its base config, ready to run any of its points (thread-safe:
/// run() only reads it).
class SweepRunner {
 public:
  /// Reads the base config (kExitIo if it cannot be read), checks it with the study's `set`
  /// and each parameter at its first value (its median for a distribution), and resolves
  /// the metrics against its columns and actuators. Every problem goes into `diag` (the
  /// study's, located in the study file) with *exit_code kExitUsage. nullopt on failure.
  static std::optional<SweepRunner> make(const Study& study, Diagnostics& diag, int* exit_code);

  const Study& study() const { return study_; }
  const std::vector<SweepMetric>& metrics() const { return metrics_; }
  /// tableHeader() with these metrics.
  const std::string& header() const { return header_; }
  /// A fingerprint of the study's runs (header, config text, set, ids): a journal of
  /// another study is not resumed.
  std::string fingerprint(const std::vector<DesignPoint>& points) const;

  /// Runs one point. `trajectory`: also write the run's trajectory (CSV) to this file ("":
  /// no; the inverse dynamics' per-sample rows go to the same name ending .inverse.csv). `stop`: SimulationOptions::stop_flag (the run then has status "stopped").
  SweepOutcome run(const DesignPoint& point, const volatile std::sig_atomic_t* stop = nullptr,
                   const std::string& trajectory = "") const;
  /// The table row of a point and its outcome, ending with '\n'.
  std::string row(const DesignPoint& point, const SweepOutcome& outcome) const;
  /// The effective config of a point (`--print-config ID`); nullopt with the loader's
  /// messages in `diag` if the config refuses its values.
  std::optional<Config> config(const DesignPoint& point, Diagnostics& diag) const;

 private:
  SweepRunner() = default;
  /// The inverse dynamics of the study's motion with `cfg` into out.metrics; false, with
  /// out's status and message, if the motion does not fit the run's config.
  bool runInverse(const Config& cfg, const std::string& trajectory, SweepOutcome& out) const;
  Study study_;
  std::string text_;  ///< the base config's text
  std::optional<ParsedConfig> parsed_;  ///< the text parsed (once: each run copies the tree)
  bool forward_ = true;   ///< some metric needs the forward run (exosim run)
  bool inverse_ = false;  ///< some metric needs the inverse dynamics of the study's motion
  std::string motion_text_;         ///< the study's motion file (`inverse.motion`)
  std::optional<MotionTable> motion_;  ///< parsed once
  std::vector<SweepMetric> metrics_;
  std::string header_;
};

struct SweepProgress {
  long total = 0;    ///< the runs of this invocation (the shard less those done before)
  long done = 0;     ///< of them, recorded so far
  long failed = 0;   ///< of them, not completed
  long skipped = 0;  ///< already in the journal (--resume)
};

struct SweepOptions {
  std::string dir;     ///< the output directory (created if missing)
  int threads = 0;     ///< 0: the number of hardware threads
  Shard shard;
  bool resume = false;
  bool save_trajectories = false;
  /// Nonzero: start no further run (the running ones finish and are recorded).
  const volatile std::sig_atomic_t* drain = nullptr;
  /// Nonzero: stop the running runs too (not recorded); SimulationOptions::stop_flag.
  const volatile std::sig_atomic_t* abort = nullptr;
  /// After each recorded run (and once at the start), from the thread that recorded it,
  /// one call at a time.
  std::function<void(const SweepProgress&)> progress;
};

struct SweepResult {
  int exit_code = 0;     ///< kExitOk; kExitUsage (a journal of another study, no --resume), kExitIo
  std::string error;     ///< the message when exit_code is not kExitOk
  SweepProgress progress;
  bool interrupted = false;  ///< drain or abort came before every pending run was done
  std::string table;     ///< the path of the table written (DIR/results.csv)
};

/// `exosim sweep`: runs the points of `points` in `options.shard` that DIR's journal does not
/// hold yet, on a thread pool, appending each recorded row to DIR/journal.csv (one write per
/// row, so that a killed process loses only its running runs), then writes DIR/results.csv
/// atomically: every row of the journal, in design order.
SweepResult runSweep(const SweepRunner& runner, const std::vector<DesignPoint>& points, const SweepOptions& options);

/// `exosim sweep --merge DIR...`: the shards' tables as one, in design order, to `output`.
/// Refuses (kExitUsage, nothing written) a table with another header or an id in two
/// tables; ids of the study in none are listed in `*missing` (the table is written).
int mergeSweep(const SweepRunner& runner, const std::vector<DesignPoint>& points, const std::vector<std::string>& dirs,
               const std::string& output, std::vector<std::string>* missing, std::ostream& err);

}  // namespace exosim
