// exosim run: integrates a config with exodyn::sim::Simulator (CVODE) and writes the trajectory
// as CSV, JSON Lines or OpenSim .sto, optionally a JSON summary, with a progress line on a
// terminal (docs/config.md, "exosim run"). Built with exodyn::sim.
#include <algorithm>
#include <limits>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <iostream>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <sys/stat.h>
#include <sys/statvfs.h>
#include <unistd.h>

#include <exodyn/names.hpp>
#include <exodyn/sim/simulator.hpp>

#include "animate.hpp"
#include "commands.hpp"
#include "config_args.hpp"
#include "exit_codes.hpp"
#include "json.hpp"
#include "output_file.hpp"
#include "output_formats.hpp"
#include "run_core.hpp"
#include "run_sensitivity.hpp"
#include "signals.hpp"
#include "terminal_line.hpp"
#include "eval.hpp"

namespace exosim {

namespace {

// ---- the progress line (docs/config.md, "The progress line") -----------------------------

class ProgressLine {
 public:
  ProgressLine(bool enabled, double t_end) : enabled_(enabled), t_end_(t_end) {}
  ProgressLine(const ProgressLine&) = delete;
  ProgressLine& operator=(const ProgressLine&) = delete;
  ~ProgressLine() { clear(); }

  /// At an output sample: redraws the line if 0.1 s have passed since the last time.
  void update(double t) {
    if (!enabled_) return;
    const auto now = Clock::now();
    if (now - last_ < std::chrono::milliseconds(100)) return;
    last_ = now;
    const double wall = std::chrono::duration<double>(now - start_).count();
    const double rate = wall > 0 ? t / wall : 0.0;
    const std::string eta = rate > 0 ? etaText((t_end_ - t) / rate) : "-";
    char line[160];
    const int len = std::snprintf(line, sizeof line, "exosim run: t = %.6g / %.6g s  %5.1f%%  %.3g s/s  ETA %s",
                                  t, t_end_, 100.0 * t / t_end_, rate, eta.c_str());
    line_.draw(line, len, sizeof line);
  }

  /// Erases the line (before any message, and at the end), leaving the cursor at column 0.
  void clear() { line_.clear(); }

 private:
  using Clock = std::chrono::steady_clock;
  bool enabled_;
  double t_end_;
  Clock::time_point start_ = Clock::now(), last_ = start_;
  TerminalLine line_;
};

// ---- the command -----------------------------------------------------------------------

struct RunArgs {
  ConfigArgs config;
  std::string output = "-";
  std::string summary;
  std::string format;  ///< "" : from the output's extension
  std::string html;    ///< --html: the viewer of the run (docs/viewer.md)
  std::string max_output;  ///< --max-output SIZE ("": kDefaultMaxOutput)
  std::vector<std::string> sensitivity;  ///< --sensitivity KEY (repeatable)
  bool sensitivity_error_control = false;  ///< --sensitivity-error-control
  bool quiet = false;
};

/// A character device (/dev/null): its output is not stored, so neither bounded nor checked.
bool isDevice(const std::string& path) {
  struct stat st {};
  return path != "-" && ::stat(path.c_str(), &st) == 0 && S_ISCHR(st.st_mode);
}

/// The free bytes of the file system that holds `path` (its directory), or infinity if
/// not known.
double freeBytesFor(const std::string& path) {
  const std::size_t slash = path.rfind('/');
  const std::string dir = slash == std::string::npos ? "." : path.substr(0, slash == 0 ? 1 : slash);
  struct statvfs vfs {};
  if (::statvfs(dir.c_str(), &vfs) != 0) return std::numeric_limits<double>::infinity();
  return static_cast<double>(vfs.f_bavail) * static_cast<double>(vfs.f_frsize);
}

int runRun(const RunArgs& args) {
  int load_rc = kExitOk;
  const std::optional<Config> loaded = loadConfigArgs(args.config, &load_rc);
  if (!loaded) return load_rc;
  const Config& cfg = *loaded;
  if (args.config.print_config) return writeStdout(effectiveConfigYaml(cfg));
  std::string error;
  if (!checkRunSettings(cfg, std::cerr)) return kExitUsage;
  if (!args.summary.empty() && args.summary != "-" && args.summary == args.output) {
    std::cerr << "exosim: --output and --summary name the same file '" << args.summary << "'\n";
    return kExitUsage;
  }
  if (args.summary == "-" && args.output == "-") {
    std::cerr << "exosim: --output and --summary cannot both be standard output\n";
    return kExitUsage;
  }

  std::optional<OutputFormat> format =
      args.format.empty() ? formatFromPath(args.output, &error) : formatFromName(args.format);
  if (!format) {
    std::cerr << "exosim: " << error << '\n';
    return kExitUsage;
  }
  const std::optional<double> max_output_arg = maxOutputOption(args.max_output, std::cerr);
  if (!max_output_arg) return kExitUsage;
  const double max_output = *max_output_arg;
  // What validate and eval reject (a vertical link, M not positive definite) is bad config
  // here too: exit 2, as there, rather than a simulation failure at t = 0.
  Diagnostics diag(cfg.source);
  const std::optional<EvalResult> ev = evaluate(cfg, diag, EvalOptions{false});
  if (!ev) {
    diag.print(std::cerr);
    return kExitUsage;
  }
  RunViewer viewer(cfg, args.html);
  if (const int rc = viewer.check(args.output); rc != kExitOk) return rc;
  const bool to_terminal = (args.output == "-" || args.summary == "-") && ::isatty(1);

  exodyn::sim::Simulator sim = makeSimulator(cfg, signalFlag());
  // --sensitivity: the parameters, refused (exit 2) when not supported (docs/config.md,
  // "Sensitivities"; docs/simulation.md 8).
  std::vector<SensitivityKey> sens_keys;
  for (const std::string& key : args.sensitivity) {
    const std::optional<SensitivityKey> k = sensitivityKey(cfg, key, &error);
    if (!k) {
      std::cerr << cfg.source << ": --sensitivity " << error << '\n';
      return kExitUsage;
    }
    sens_keys.push_back(*k);
  }
  std::unique_ptr<exodyn::sim::Sensitivity> sens;
  if (!sens_keys.empty()) {
    if (cfg.simulation.method == exodyn::sim::SimulationOptions::Method::ERK) {
      std::cerr << cfg.source << ": --sensitivity needs CVODES (simulation.method bdf, adams or auto); "
                << "erk (ARKODE) has no forward sensitivities: use method bdf\n";
      return kExitUsage;
    }
    std::vector<exodyn::sim::SensitivityParameter> params;
    for (const SensitivityKey& k : sens_keys) params.push_back(k.parameter);
    try {
      sens = std::make_unique<exodyn::sim::Sensitivity>(sim, std::move(params), args.sensitivity_error_control);
    } catch (const std::invalid_argument& e) {
      std::cerr << cfg.source << ": --sensitivity: " << e.what() << '\n';
      return kExitUsage;
    }
    sim.setHooks(sens.get());
  }
  std::vector<std::string> columns = trajectoryColumns(sim.system());
  for (const std::string& c : sensitivityColumns(cfg, sens_keys)) columns.push_back(c);
  const std::unique_ptr<TrajectoryWriter> writer = makeTrajectoryWriter(*format, columns);
  // The output's size, estimated before anything is written (docs/config.md, "Output size").
  const bool stored = !isDevice(args.output);
  const double rows_expected = estimatedRows(cfg.simulation.t_end, cfg.simulation.dt_out);
  const double bytes = stored ? estimatedBytes(*format, writer->columns(), rows_expected) : 0.0;
  for (const std::string& w : runWarnings(cfg, *ev, bytes, rows_expected, max_output))
    std::cerr << cfg.source << ": warning: " << w << '\n';
  if (bytes > max_output) {
    std::cerr << "exosim: the trajectory would be about " << formatSize(bytes) << " (" << rows_expected
              << " rows of " << writer->columns().size() << " columns, " << formatName(*format)
              << "), more than --max-output " << formatSize(max_output)
              << "; give --max-output SIZE (or none) to write it, or a larger simulation.dt_out\n";
    return kExitLimit;
  }
  // `--max-output none` (a run meant to be stopped) checks no free space either.
  if (stored && args.output != "-" && !std::isinf(max_output)) {
    // A .sto file's rows are kept aside beside it until its header is written: twice the size.
    const double needed = bytes * (writer->headerAtEnd() ? 2 : 1);
    const double free_bytes = freeBytesFor(args.output);
    if (needed > free_bytes) {
      std::cerr << "exosim: the trajectory would need about " << formatSize(needed) << " on the file system of '"
                << args.output << "', which has " << formatSize(free_bytes)
                << " free; free some space or write elsewhere\n";
      return kExitLimit;
    }
  }
  ProgressLine progress(!args.quiet && ::isatty(2) && !to_terminal, cfg.simulation.t_end);

  OutputFile out, summary;
  if (!out.open(args.output, &error)) {
    std::cerr << "exosim: " << error << '\n';
    return kExitIo;
  }
  if (!args.summary.empty()) {
    if (!summary.open(args.summary, &error)) {
      std::cerr << "exosim: " << error << '\n';
      return kExitIo;
    }
  }
  // The rows of a .sto file wait in a scratch file (not in memory) for their header.
  Spool spool;
  const bool spooled = writer->headerAtEnd();
  if (spooled && !spool.open(args.output, &error)) {
    std::cerr << "exosim: " << error << '\n';
    return kExitIo;
  }
  auto emit = [&](const std::string& t) { return spooled ? spool.write(t) : out.write(t); };
  std::string text;
  writer->begin(text);
  emit(text);
  text.clear();

  // From here the first SIGINT/SIGTERM stops the run within a solver step, the rows kept.
  DeferSignals signals;
  double last_t = 0.0;
  std::vector<double> extended;
  Eigen::MatrixXd final_dq, final_dqd;
  const exodyn::sim::SimulationResult res =
      simulateRows(sim, cfg.q, cfg.qd, [&](const std::vector<double>& row_values, double t) {
        if (pendingSignal() != 0 || out.failed() || spool.failed()) return false;
        const std::vector<double>* vp = &row_values;
        if (sens) {  // the sample's sensitivities (Sensitivity::sample ran just before)
          extended = row_values;
          appendSensitivityValues(*sens, sens_keys, extended);
          final_dq = sens->dq();
          final_dqd = sens->dqd();
          vp = &extended;
        }
        const std::vector<double>& values = *vp;
        writer->row(values.data(), text);
        const bool written = emit(text);
        text.clear();
        if (!written) return false;
        viewer.row(writer->columns(), values);
        last_t = t;
        progress.update(t);
        return pendingSignal() == 0;
      });
  progress.clear();
  const long rows = writer->rows();
  writer->end(text);
  out.write(text);
  std::string().swap(text);
  std::string spool_error;
  if (spooled && !spool.copyTo(out, &spool_error) && !out.failed()) {
    out.abandon();
    summary.abandon();
    std::cerr << "exosim: " << spool_error << '\n';
    return kExitIo;
  }

  if (out.failed()) {  // e.g. a full disk: no partial file is left
    out.commit(&error);
    summary.abandon();
    std::cerr << "exosim: " << error << '\n';
    return kExitIo;
  }
  exodyn::sim::SimulationResult reported = res;
  const int sig = pendingSignal();
  if (res.status == exodyn::sim::SimulationStatus::Stopped && sig != 0)
    reported.message = std::string("interrupted by ") + signalName(sig) + " at t = " +
                       shortestDecimal(res.t_final) + " s";
  if (!args.summary.empty()) {
    std::string json = summaryJson(reported, rows);
    if (sens) {  // one more member, "sensitivities", before the closing brace
      const std::size_t close = json.rfind('}');
      json = json.substr(0, close);
      while (!json.empty() && (json.back() == '\n' || json.back() == ' ')) json.pop_back();
      json += ",\n  \"sensitivities\": " +
              sensitivitySummaryJson(cfg, *sens, sens_keys, sim.system().actuators(), final_dq, final_dqd) + "\n}\n";
    }
    summary.write(json);
  }

  if (!out.commit(&error)) {
    summary.abandon();
    std::cerr << "exosim: " << error << '\n';
    return kExitIo;
  }
  if (!args.summary.empty() && !summary.commit(&error)) {
    std::cerr << "exosim: " << error << '\n';
    return kExitIo;
  }
  if (const int rc = viewer.write(args.quiet); rc != kExitOk) return rc;
  // The notes after a message say what was kept; --quiet leaves them out.
  const std::string where = out.isStdout() ? std::string("standard output") : "'" + out.path() + "'";
  switch (res.status) {
    case exodyn::sim::SimulationStatus::Completed: return kExitOk;
    case exodyn::sim::SimulationStatus::Stopped:
      std::cerr << "exosim: " << reported.message;
      if (!args.quiet) std::cerr << "; " << rows << " rows written to " << where;
      std::cerr << '\n';
      return 128 + (sig != 0 ? sig : SIGINT);
    case exodyn::sim::SimulationStatus::Singular:
    case exodyn::sim::SimulationStatus::Failed:
      break;
  }
  std::cerr << "exosim: simulation failed at t = " << shortestDecimal(res.t_final) << " s: " << res.message
            << '\n';
  if (args.quiet) return kExitSimulation;
  if (rows > 0)
    std::cerr << "exosim: " << rows << " rows (up to t = " << shortestDecimal(last_t) << " s) written to "
              << where << '\n';
  else
    std::cerr << "exosim: no rows written to " << where << " (the header only)\n";
  return kExitSimulation;
}

}  // namespace

CommandAction addRunCommand(CLI::App& app) {
  CLI::App* cmd = app.add_subcommand(
      "run",
      "Integrate the config's system from its initial state to simulation.t_end (SUNDIALS "
      "CVODE) and write the trajectory as CSV, JSON Lines or OpenSim .sto");
  auto args = std::make_shared<RunArgs>();
  addConfigArgs(*cmd, args->config, ConfigArgsOptions{true, true});
  cmd->add_option("-o,--output", args->output,
                  "the trajectory file to write (default: standard output, also '-'); written to a "
                  "temporary file beside it and renamed into place at the end")
      ->type_name("FILE");
  cmd->add_option("-f,--format", args->format,
                  "csv, jsonl (JSON Lines) or sto (OpenSim); default: from the extension of -o "
                  "(.csv; .jsonl, .ndjson; .sto, .mot), CSV for standard output or a name without one")
      ->check(CLI::IsMember({"csv", "jsonl", "sto"}));
  cmd->add_option("--summary", args->summary,
                  "also write a JSON summary (status, CVODE statistics, energy balance, "
                  "actuator work) to this file ('-': standard output)")
      ->type_name("FILE");
  cmd->add_option("--html", args->html,
                  "also write the viewer of the run, a self-contained HTML file (exosim animate, "
                  "docs/viewer.md); without -o the trajectory is then not written")
      ->type_name("FILE");
  cmd->add_option("--max-output", args->max_output,
                  "refuse (exit 5) a trajectory estimated larger than SIZE (bytes, or 500M, 10G, 2T; "
                  "none: no limit and no free-space check; default 2G); the estimate: rows t_end / dt_out + 1, 22 bytes a "
                  "number (docs/config.md, \"Output size\")")
      ->type_name("SIZE");
  cmd->add_option("--sensitivity", args->sensitivity,
                  "also integrate the forward sensitivities of the run to the parameter at this key path "
                  "(repeatable): links[i].stiffness, links[i].length.delta.sine.amplitude, "
                  "links[i].initial.psi, ...; writes d(x)/d(KEY) columns and the summary's "
                  "\"sensitivities\" (docs/config.md, \"Sensitivities\"); method bdf, adams or auto")
      ->type_name("KEY")
      ->expected(1)
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
  cmd->add_flag("--sensitivity-error-control", args->sensitivity_error_control,
                "with --sensitivity: put the sensitivities in CVODES' error test (about twice the steps; "
                "default: out of it, as in CVODES; docs/simulation.md 8.3)");
  cmd->add_flag("-q,--quiet", args->quiet,
                "no progress line, and no notes after an error on what was written (the error "
                "messages stay)");
  cmd->footer(
      "Columns: t, phi_1..phi_n, psi_1..psi_n, l_1..l_n, dphi_1.., dpsi_1.., dl_1.., "
      "x_i,y_i,z_i of each link's distal end, T, V, E, W_in, D, then one column per actuator "
      "(M_phi_i, M_psi_i, Fa_i, F_i); SI units (radians), links numbered from 1. CSV: a header "
      "row, then a row per sample; JSON Lines: one object per sample with these names; .sto: "
      "OpenSim's Storage header (version=1, nRows, nColumns, inDegrees=no, endheader), then "
      "tab-separated with t named 'time' (docs/config.md).\n"
      "The same config gives the same output byte for byte. A progress line (simulated time, "
      "rate, ETA) is shown on stderr when it is a terminal, unless --quiet.\n"
      "On a solver failure or a coordinate singularity the rows up to it are kept and the exit "
      "code is 3; SIGINT stops the run (within one solver step), keeps the rows and exits with "
      "130 (SIGTERM: 143).\n\n" +
      std::string(kExitCodesHelp));
  return [cmd, args]() {
    if (cmd->parsed() && !args->html.empty() && cmd->count("--output") == 0) args->output = "/dev/null";
    return cmd->parsed() ? runRun(*args) : -1;
  };
}

}  // namespace exosim
