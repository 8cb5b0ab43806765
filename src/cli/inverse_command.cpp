// exosim inverse: inverse dynamics of a measured or planned motion — the efforts the config's
// actuators must deliver, residuals, joint reactions and the actuator-sizing summary
// (docs/config.md, "exosim inverse"). Files are written whole or not at all (OutputFile).
#include <iostream>
#include <memory>

#include "commands.hpp"
#include "config_args.hpp"
#include "exit_codes.hpp"
#include "inverse_core.hpp"
#include "motion_file.hpp"
#include "output_file.hpp"
#include "output_formats.hpp"

namespace exosim {

namespace {

struct InverseArgs {
  ConfigArgs config;
  std::string motion;
  std::string output = "-";
  std::string summary;
  std::string report;
  std::string format;
  InverseSettings settings;
};

int runInverse(const InverseArgs& args) {
  int load_rc = kExitOk;
  const std::optional<Config> loaded = loadConfigArgs(args.config, &load_rc);
  if (!loaded) return load_rc;
  const Config& cfg = *loaded;
  std::string option;
  if (const std::string why = inverseSettingsError(args.settings, &option); !why.empty()) {
    std::cerr << "exosim: --" << option << ' ' << why << '\n';
    return kExitUsage;
  }
  const std::vector<std::string> outs = {args.output, args.summary, args.report};
  for (std::size_t a = 0; a < outs.size(); ++a)
    for (std::size_t b = a + 1; b < outs.size(); ++b)
      if (!outs[a].empty() && outs[a] == outs[b]) {
        std::cerr << "exosim: --output, --summary and --report must name different files ('" << outs[a] << "' twice"
                  << (outs[a] == "-" ? ": give -o FILE to send the summary or report to standard output" : "") << ")\n";
        return kExitUsage;
      }
  std::string text, error;
  if (!readTextFile(args.motion, &text, &error)) {
    std::cerr << "exosim: " << error << '\n';
    return kExitIo;
  }
  MotionTable table;
  Diagnostics diag(args.motion);
  PreparedMotion motion;
  if (!parseMotion(text, &table, &diag) || !prepareMotion(cfg, table, args.settings, &motion, &diag)) {
    diag.print(std::cerr);
    return kExitUsage;
  }
  const InverseResult r = inverseDynamicsOf(cfg, motion);

  std::string format_error;
  const std::optional<OutputFormat> format =
      args.format.empty() ? formatFromPath(args.output, &format_error) : formatFromName(args.format);
  if (!format) {
    std::cerr << "exosim: " << format_error << '\n';
    return kExitUsage;
  }
  // Every output is complete before any is committed: nothing is half-written.
  OutputFile out, summary, report;
  if (!out.open(args.output, &error) || (!args.summary.empty() && !summary.open(args.summary, &error)) ||
      (!args.report.empty() && !report.open(args.report, &error))) {
    std::cerr << "exosim: " << error << '\n';
    return kExitIo;
  }
  out.write(inverseRowsText(r, *format));
  if (!args.summary.empty()) summary.write(sizingJson(cfg, motion, r, args.settings, args.motion));
  if (!args.report.empty()) report.write(sizingMarkdown(cfg, motion, r, args.settings, args.motion));
  // A failed write (a full disk, `ulimit -f`) is named by commit(), which also removes
  // that temporary; the others are removed by their destructors.
  for (OutputFile* f : {&out, &summary, &report})
    if (f->failed() && error.empty()) f->commit(&error);
  if (!error.empty() || !out.commit(&error) || (!args.summary.empty() && !summary.commit(&error)) ||
      (!args.report.empty() && !report.commit(&error))) {
    std::cerr << "exosim: " << error << '\n';
    return kExitIo;
  }
  return kExitOk;
}

}  // namespace

CommandAction addInverseCommand(CLI::App& app) {
  CLI::App* cmd = app.add_subcommand(
      "inverse",
      "Inverse dynamics of a measured or planned motion: the efforts of the config's actuators "
      "(joint motors, torques, axial forces, prescribed lengths) that produce it, the residual "
      "generalized forces, the joint reactions and an actuator-sizing summary");
  auto args = std::make_shared<InverseArgs>();
  addConfigArgs(*cmd, args->config, ConfigArgsOptions{true, false});
  cmd->add_option("--motion", args->motion,
                  "the motion: exosim run output (CSV, JSON Lines, .sto), a CSV of time and coordinates, or "
                  "OpenSim's .mot/.sto")
      ->required()
      ->type_name("FILE");
  cmd->add_option("-o,--output", args->output, "the per-sample results (default: standard output)")
      ->type_name("FILE");
  cmd->add_option("-f,--format", args->format, "csv, jsonl or sto; default: from the extension of -o")
      ->check(CLI::IsMember({"csv", "jsonl", "sto"}));
  cmd->add_option("--summary", args->summary, "the actuator-sizing summary as JSON ('-': standard output)")
      ->type_name("FILE");
  cmd->add_option("--report", args->report, "the actuator-sizing summary as Markdown")->type_name("FILE");
  cmd->add_option("--map", args->settings.maps,
                  "TARGET=COLUMN or TARGET=-COLUMN: read exosim's coordinate TARGET (theta1_2, phi_1, l_2, ...) "
                  "from the motion's COLUMN, negated with '-' (repeatable)")
      ->type_name("MAP");
  cmd->add_option("--angles", args->settings.angles,
                  "the unit of the motion's angles: rad or deg (default: a Storage file's inDegrees, else rad)")
      ->check(CLI::IsMember({"rad", "deg"}));
  cmd->add_option("--coordinates", args->settings.coordinates,
                  "which angles of the motion to read: absolute (phi_i, psi_i) or joint (theta1_i, theta2_i); "
                  "default: absolute when the motion has them (exosim's own run output has both)")
      ->check(CLI::IsMember({"absolute", "joint"}));
  cmd->add_option("--filter-hz", args->settings.filter_hz,
                  "low-pass the coordinates with a zero-lag Butterworth filter of this cutoff [Hz] before "
                  "differentiating (default: no filter; the file's rate columns are then not used)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--filter-order", args->settings.filter_order, "the filter's order: even, 2..8 (default 4)");
  cmd->add_option("--stencil", args->settings.stencil,
                  "samples of the differentiation stencil: odd, 3..15 (default 7)")
      ->check(CLI::Range(3, 15));
  cmd->add_option("--period", args->settings.period,
                  "the motion's period [s]: the summary also gives each complete cycle's figures")
      ->check(CLI::PositiveNumber);
  cmd->footer(
      "Columns: t, theta1_i, theta2_i, dtheta1_i, dtheta2_i, Q_<coordinate> (the generalized forces M q'' + h "
      "- Q_ext), one column per actuator (its effort, named as by exosim run: M_phi_i, M_psi_i, Fa_i, F_i, "
      "tau1_i, tau2_i), speed_<actuator>, P_<actuator> (power), res_<coordinate> (residual generalized "
      "forces), Rx_i, Ry_i, Rz_i (the force on link i through its joint, world frame) and Rpx_i, Rpy_i, "
      "Rpz_i (the same in the parent's body frame); SI units (docs/config.md, \"exosim inverse\").\n\n" +
      std::string(kExitCodesHelp));
  return [cmd, args]() { return cmd->parsed() ? runInverse(*args) : -1; };
}

}  // namespace exosim
