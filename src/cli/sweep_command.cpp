// exosim sweep: a design study — many runs of one config with parameters varied over a grid,
// random or Latin hypercube design — on a thread pool, into one results table; sharded over
// machines (--shard, --merge), resumable (docs/sweep.md). Built with exodyn::sim.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <iostream>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <unistd.h>

#include "commands.hpp"
#include "config_args.hpp"
#include "exit_codes.hpp"
#include "json.hpp"
#include "output_file.hpp"
#include "signals.hpp"
#include "sweep_run.hpp"
#include "sweep_study.hpp"
#include "terminal_line.hpp"

namespace exosim {

namespace {

// ---- the progress line (docs/sweep.md, "Progress") ----------------------------------------

class SweepProgressLine {
 public:
  explicit SweepProgressLine(bool enabled) : enabled_(enabled) {}
  ~SweepProgressLine() { clear(); }
  SweepProgressLine(const SweepProgressLine&) = delete;
  SweepProgressLine& operator=(const SweepProgressLine&) = delete;

  void update(const SweepProgress& p) {
    if (!enabled_) return;
    const auto now = Clock::now();
    if (p.done < p.total && line_.shown() && now - last_ < std::chrono::milliseconds(100)) return;
    last_ = now;
    const double wall = std::chrono::duration<double>(now - start_).count();
    const double rate = wall > 0 ? static_cast<double>(p.done) / wall : 0.0;
    const std::string eta = rate > 0 ? etaText(static_cast<double>(p.total - p.done) / rate) : "-";
    char line[200];
    const int len = std::snprintf(line, sizeof line, "exosim sweep: %ld / %ld runs  %ld failed  %.3g runs/s  ETA %s",
                                  p.done, p.total, p.failed, rate, eta.c_str());
    line_.draw(line, len, sizeof line);
  }
  void clear() { line_.clear(); }

 private:
  using Clock = std::chrono::steady_clock;
  bool enabled_;
  Clock::time_point start_ = Clock::now(), last_ = start_;
  TerminalLine line_;
};

// ---- the command ----------------------------------------------------------------------------

struct SweepArgs {
  std::string study;
  int jobs = 0;
  std::string output;
  std::string shard;
  bool resume = false;
  bool dry_run = false;
  std::vector<std::string> merge;
  bool save_trajectories = false;
  std::string print_config;
  bool quiet = false;
};

std::string defaultOutput(const std::string& study) {
  std::string base = study.substr(study.rfind('/') + 1);
  for (const char* ext : {".yaml", ".yml"}) {
    const std::string e = ext;
    if (base.size() > e.size() && base.compare(base.size() - e.size(), e.size(), e) == 0) base.resize(base.size() - e.size());
  }
  return base + "_sweep";
}

int runSweepCommand(const SweepArgs& args) {
  std::string text, error;
  if (!readStudyFile(args.study, &text, &error)) {  // a config's size cap: exit 4 beyond it
    std::cerr << "exosim: " << error << '\n';
    return kExitIo;
  }
  StudyLoad loaded = loadStudy(text, args.study == "-" ? "<stdin>" : args.study);
  if (!loaded.study) {
    loaded.diagnostics.print(std::cerr);
    return kExitUsage;
  }
  int rc = kExitOk;
  const std::optional<SweepRunner> runner = SweepRunner::make(*loaded.study, loaded.diagnostics, &rc);
  if (!runner) {
    loaded.diagnostics.print(std::cerr);
    return rc;
  }
  Shard shard;
  if (!args.shard.empty()) {
    const std::optional<Shard> s = parseShard(args.shard, &error);
    if (!s) {
      std::cerr << "exosim: " << error << '\n';
      return kExitUsage;
    }
    shard = *s;
  }
  long duplicates = 0;
  const std::vector<DesignPoint> points = expandDesign(*loaded.study, &duplicates);
  const std::string output = args.output.empty() ? defaultOutput(args.study) : args.output;

  if (!args.print_config.empty()) {
    const auto it = std::find_if(points.begin(), points.end(), [&](const DesignPoint& p) { return p.id == args.print_config; });
    if (it == points.end()) {
      std::cerr << "exosim: no run with the id '" << args.print_config << "' in " << args.study
                << " (exosim sweep --dry-run lists them)\n";
      return kExitUsage;
    }
    Diagnostics diag;
    const std::optional<Config> cfg = runner->config(*it, diag);
    if (!cfg) {
      std::cerr << "exosim: the config refuses the values of run " << it->id << ":\n";
      diag.print(std::cerr);
      return kExitUsage;
    }
    return writeStdout(effectiveConfigYaml(*cfg));
  }

  if (args.dry_run) {
    std::string out = "index:int,id:str";
    for (const StudyParameter& p : loaded.study->parameters) out += "," + p.name + (p.numeric ? ":f64" : ":str");
    out += '\n';
    long n = 0;
    for (const DesignPoint& p : points) {
      if (!shard.contains(p.id)) continue;
      ++n;
      out += std::to_string(p.index) + "," + p.id;
      for (const StudyValue& v : p.values) {
        out += ',';
        appendCsvCell(out, v.cell);
      }
      out += '\n';
    }
    if (!args.quiet) {
      std::cerr << "exosim sweep: " << points.size() << " runs";
      if (duplicates) std::cerr << " (" << duplicates << " repeated design points left out)";
      if (shard.n > 1) std::cerr << "; shard " << shard.k << "/" << shard.n << ": " << n;
      std::cerr << '\n';
    }
    return writeStdout(out);
  }

  if (!args.merge.empty()) {
    std::vector<std::string> missing;
    const int merged = mergeSweep(*runner, points, args.merge, output, &missing, std::cerr);
    if (merged != kExitOk) return merged;
    if (!missing.empty()) {
      std::cerr << "exosim: " << missing.size() << " of " << points.size() << " runs are in none of the tables:";
      for (std::size_t k = 0; k < missing.size() && k < 10; ++k) std::cerr << ' ' << missing[k];
      if (missing.size() > 10) std::cerr << " ...";
      std::cerr << "\nexosim: the merged table (without them) is " << output << "/results.csv\n";
      return kExitSimulation;
    }
    if (!args.quiet)
      std::cerr << "exosim sweep: " << points.size() << " runs merged from " << args.merge.size() << " tables into "
                << output << "/results.csv\n";
    return kExitOk;
  }

  DeferSignals signals(2);  // the first: no further run; the second: stop the running ones
  IgnoreSigpipe no_sigpipe;  // a closed stderr pipe must not end the study
  SweepProgressLine line(!args.quiet && ::isatty(2));
  SweepOptions options;
  options.dir = output;
  options.threads = args.jobs;
  options.shard = shard;
  options.resume = args.resume;
  options.save_trajectories = args.save_trajectories;
  options.drain = signalFlag();
  options.abort = abortFlag();
  options.progress = [&](const SweepProgress& p) { line.update(p); };
  const auto start = std::chrono::steady_clock::now();
  const SweepResult res = runSweep(*runner, points, options);
  line.clear();
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (res.exit_code != kExitOk) {
    std::cerr << "exosim: " << res.error << '\n';
    return res.exit_code;
  }
  const SweepProgress& p = res.progress;
  if (const int sig = pendingSignal(); res.interrupted && sig != 0) {
    std::cerr << "exosim: interrupted by " << signalName(sig) << ": " << p.done << " of " << p.total
              << " runs recorded; exosim sweep " << args.study << " -o " << output << " --resume continues\n";
    return 128 + sig;
  }
  if (!args.quiet) {
    std::cerr << "exosim sweep: " << p.done << " runs in " << shortestDecimal(std::round(wall * 100) / 100) << " s";
    if (p.failed) std::cerr << ", " << p.failed << " not completed (status and message in the table)";
    if (p.skipped) std::cerr << "; " << p.skipped << " done before";
    std::cerr << "; table: " << res.table << '\n';
  }
  return kExitOk;
}

}  // namespace

CommandAction addSweepCommand(CLI::App& app) {
  CLI::App* cmd = app.add_subcommand(
      "sweep",
      "Run a design study: a config's parameters varied over a grid, random or Latin hypercube design, "
      "on a thread pool, into one results table (docs/sweep.md)");
  auto args = std::make_shared<SweepArgs>();
  cmd->add_option("STUDY", args->study, "the study file (YAML, docs/sweep.md)")->required();
  cmd->add_option("-j,--jobs", args->jobs, "runs at once (default: the number of hardware threads)")
      ->check(CLI::Range(1, 4096));
  cmd->add_option("-o,--output", args->output,
                  "the output directory: journal.csv, results.csv, runs/ (default: STUDY's name with _sweep, "
                  "in the current directory)")
      ->type_name("DIR");
  cmd->add_option("--shard", args->shard, "run only the K-th of N slices of the study, split by run id (1 <= K <= N)")
      ->type_name("K/N");
  cmd->add_flag("--resume", args->resume, "continue the study in DIR: the runs its journal holds are not run again");
  cmd->add_flag("--dry-run", args->dry_run, "list the runs (index, id, parameter values) as CSV on stdout and exit");
  cmd->add_option("--merge", args->merge, "merge the tables of these shards' directories into -o DIR/results.csv")
      ->type_name("DIR...");
  cmd->add_flag("--save-trajectories", args->save_trajectories, "also write each run's trajectory, DIR/runs/ID.csv");
  cmd->add_option("--print-config", args->print_config, "print the effective config of the run with this id and exit")
      ->type_name("ID");
  cmd->add_flag("-q,--quiet", args->quiet, "no progress line and no closing note (errors stay)");
  cmd->footer(
      "Each run's row: index, id, the parameter values, status, message, wall_time, the metrics. A failed run is "
      "a row with its status (singular, failed, invalid, error) and message; the study goes on.\n"
      "SIGINT/SIGTERM: no further run starts, the running ones are recorded, the table is written and the exit code "
      "is 130/143; a second signal stops the running runs too. --resume then continues.\n"
      "--merge: 3 if some runs are in none of the tables (listed; the merged table is written).\n\n" +
      std::string(kExitCodesHelp));
  return [cmd, args]() { return cmd->parsed() ? runSweepCommand(*args) : -1; };
}

}  // namespace exosim
