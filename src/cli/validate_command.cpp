// exosim validate: checks a config and prints a summary of it — links, topology, degrees
// of freedom, axial natural frequencies (docs/config.md, "exosim validate").
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include <exodyn/rules/mass.hpp>

#include "commands.hpp"
#include "config_args.hpp"
#include "eval.hpp"
#include "exit_codes.hpp"
#include "output_file.hpp"
#include "output_formats.hpp"
#include "json.hpp"

namespace exosim {

namespace {

constexpr double kPi = 3.14159265358979323846;

struct ValidateArgs {
  ConfigArgs config;
  std::string format = "text";
  std::string max_output;  ///< --max-output SIZE, as exosim run's ("": its default)
};

/// The axial oscillation of one elastic link with a spring (docs/config.md, "exosim
/// validate"): isolated, its proximal end fixed, the axial mass is m n^2 (the COM moves at
/// n l'); carrying its distal links, it is M's l_i diagonal at the initial state.
struct AxialMode {
  int link = 0;
  double k = 0;
  double isolated_mass = 0, isolated_omega = 0;
  double mass = 0, omega = 0;  ///< M(q0)'s l_i diagonal, sqrt(k / it)
  double period() const { return 2 * kPi / omega; }
};

struct Summary {
  const Config* cfg = nullptr;
  std::vector<AxialMode> modes;
  double total_mass = 0;
  int fastest = -1;  ///< index into modes of the largest omega
  std::vector<std::string> warnings;
};

std::string g6(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

/// "elastic", "prescribed" or "rigid".
const char* lengthModeName(const Config& c, int i) {
  const exodyn::LengthMode m = c.inputs[static_cast<std::size_t>(i)].length_mode;
  return m == exodyn::LengthMode::Rigid ? "rigid" : m == exodyn::LengthMode::Prescribed ? "prescribed" : "elastic";
}

bool prescribed(const Config& c, int i) {
  return exodyn::lengthImposed(c.inputs[static_cast<std::size_t>(i)].length_mode);  // or rigid
}

std::string parentName(const Config& c, int i) {
  const int p = c.model.parent(i);
  return p == exodyn::kBase ? "base" : c.names[static_cast<std::size_t>(p)];
}

Summary summarize(const Config& cfg, const EvalResult& ev) {
  Summary s;
  s.cfg = &cfg;
  const exodyn::Model& m = cfg.model;
  for (int i = 0; i < cfg.nlinks(); ++i) {
    const exodyn::Link& l = m.link(i);
    s.total_mass += l.mass;
    if (prescribed(cfg, i) || !(l.stiffness > 0)) continue;
    AxialMode a;
    a.link = i;
    a.k = l.stiffness;
    a.isolated_mass = exodyn::rules::muDiag(l.mass, l.com_ratio, 0.0);  // M1 of the link alone
    a.isolated_omega = std::sqrt(a.k / a.isolated_mass);  // inf for com_ratio 0
    const int r = m.idxLength(i);
    a.mass = ev.M_diagonal[r];
    a.omega = std::sqrt(a.k / a.mass);
    if (s.fastest < 0 || a.omega > s.modes[static_cast<std::size_t>(s.fastest)].omega)
      s.fastest = static_cast<int>(s.modes.size());
    s.modes.push_back(a);
  }
  if (s.fastest >= 0) {
    const AxialMode& f = s.modes[static_cast<std::size_t>(s.fastest)];
    const double dt = cfg.simulation.dt_out;
    if (dt > f.period() / 2)
      s.warnings.push_back(
          "simulation.dt_out = " + shortestDecimal(dt) + " s is more than half the fastest axial period " +
          g6(f.period()) + " s (" + cfg.linkLabel(f.link) +
          "): the CSV rows alias that oscillation; dt_out <= " + g6(f.period() / 10) +
          " s resolves it with 10 rows a period");
  }
  return s;
}

// ---- text ------------------------------------------------------------------------------

/// Columns padded to their widest cell.
std::string table(const std::vector<std::vector<std::string>>& rows, const std::string& indent) {
  std::vector<std::size_t> w;
  for (const auto& r : rows)
    for (std::size_t c = 0; c < r.size(); ++c) {
      if (w.size() <= c) w.push_back(0);
      w[c] = std::max(w[c], r[c].size());
    }
  std::string out;
  for (const auto& r : rows) {
    std::string line = indent;
    for (std::size_t c = 0; c < r.size(); ++c) {
      line += r[c];
      if (c + 1 < r.size()) line += std::string(w[c] - r[c].size() + 2, ' ');
    }
    out += line + "\n";
  }
  return out;
}

/// Deeper trees than this are not drawn: the indentation alone would be O(n * depth) text
/// (200 MB for a chain of 10,000 links); the links table names each parent anyway.
constexpr int kMaxDrawnDepth = 64;

/// base, then each link under its parent: "├── " before all but the last child, "└── "
/// before the last, and "│   " or "    " continuing the lines of the levels above.
void drawTree(const Config& cfg, const std::vector<std::vector<int>>& children, int node,
              const std::string& prefix, std::string& out) {
  const std::vector<int>& kids = children[static_cast<std::size_t>(node + 1)];
  for (std::size_t k = 0; k < kids.size(); ++k) {
    const bool last = k + 1 == kids.size();
    const int j = kids[k];
    out += prefix + (last ? "└── " : "├── ") + cfg.names[static_cast<std::size_t>(j)] + " (" +
           std::to_string(j + 1) + ")\n";
    drawTree(cfg, children, j, prefix + (last ? "    " : "│   "), out);
  }
}

/// The topology section's tree, or a line saying why it is not drawn.
void drawTopology(const Config& cfg, std::string& out) {
  const int n = cfg.nlinks();
  std::vector<std::vector<int>> children(static_cast<std::size_t>(n + 1));  // [0]: the base's
  std::vector<int> depth(static_cast<std::size_t>(n), 1);
  int deepest = 0;
  for (int j = 0; j < n; ++j) {
    const int p = cfg.model.parent(j);
    children[static_cast<std::size_t>(p + 1)].push_back(j);
    if (p != exodyn::kBase) depth[static_cast<std::size_t>(j)] = depth[static_cast<std::size_t>(p)] + 1;
    deepest = std::max(deepest, depth[static_cast<std::size_t>(j)]);
  }
  if (deepest > kMaxDrawnDepth) {
    out += "  (" + std::to_string(deepest) + " levels deep: not drawn beyond " +
           std::to_string(kMaxDrawnDepth) + "; the links table gives each link's parent)\n";
    return;
  }
  drawTree(cfg, children, exodyn::kBase, "  ", out);
}

std::string joined(const std::vector<std::string>& v) {
  std::string out;
  for (std::size_t k = 0; k < v.size(); ++k) out += (k ? ", " : "") + v[k];
  return out;
}

std::string text(const Summary& s) {
  const Config& cfg = *s.cfg;
  const exodyn::Model& m = cfg.model;
  const int n = cfg.nlinks();
  std::string out;
  out += cfg.source + ": valid (schema_version " + std::to_string(cfg.schema_version) + "), " +
         std::to_string(n) + (n == 1 ? " link, " : " links, ") + std::to_string(3 * n) +
         " coordinates\n\n";

  out += "links (m [kg], n = com_ratio, I [kg m^2] about the COM, l0 = rest_length [m], k [N/m], c [N s/m]):\n";
  std::vector<std::vector<std::string>> rows{
      {"#", "name", "parent", "m", "n", "I", "l0", "k", "c", "length"}};
  for (int i = 0; i < n; ++i) {
    const exodyn::Link& l = m.link(i);
    rows.push_back({std::to_string(i + 1), cfg.names[static_cast<std::size_t>(i)], parentName(cfg, i),
                    shortestDecimal(l.mass), shortestDecimal(l.com_ratio), shortestDecimal(l.inertia),
                    shortestDecimal(l.rest_length), shortestDecimal(l.stiffness),
                    shortestDecimal(l.damping), lengthModeName(cfg, i)});
  }
  out += table(rows, "  ");
  out += "total mass: " + shortestDecimal(s.total_mass) + " kg\n";
  out += "gravity: " + vectorText(cfg.chart.transpose() * m.gravity()) + " m/s^2\n";  // in the user's world
  if (cfg.chart_given) {
    out += "angle chart: pole " + vectorText(cfg.chart.row(2).transpose()) + ", azimuth_zero " +
           vectorText(cfg.chart.row(0).transpose()) +
           " (phi, psi measured from them)\n";
  }
  out += "\n";

  out += "topology:\n  base\n";
  drawTopology(cfg, out);
  out += "\n";

  out += "coordinates (block order):\n";
  rows.clear();
  const std::vector<std::string> coordinates = cfg.coordinateNames();
  for (int k = 0; k < 3 * n; ++k) {
    const int i = k % n;
    std::string status = "free";
    if (k >= 2 * n)
      status = prescribed(cfg, i) ? "prescribed: rest_length + delta(t)"
                                  : "free: elastic (spring k, damper c)";
    rows.push_back({coordinates[static_cast<std::size_t>(k)], cfg.names[static_cast<std::size_t>(i)], status});
  }
  out += table(rows, "  ");
  const std::vector<std::string> state = cfg.stateNames();
  out += "state integrated by exosim run (" + std::to_string(state.size()) +
         " components, the order of simulation.atol): " + joined(state) + "\n\n";

  out += "axial natural frequencies (elastic links with k > 0, at the initial state):\n";
  if (s.modes.empty()) {
    out += "  none: no elastic link has a spring (stiffness > 0)\n";
  } else {
    rows = {{"link", "k [N/m]", "m n^2 [kg]", "isolated [rad/s]", "[Hz]", "M_ll [kg]",
             "carrying [rad/s]", "[Hz]", "period [s]"}};
    for (const AxialMode& a : s.modes)
      rows.push_back({std::to_string(a.link + 1) + " " + cfg.names[static_cast<std::size_t>(a.link)],
                      g6(a.k), g6(a.isolated_mass), g6(a.isolated_omega),
                      g6(a.isolated_omega / (2 * kPi)), g6(a.mass), g6(a.omega),
                      g6(a.omega / (2 * kPi)), g6(a.period())});
    out += table(rows, "  ");
    out += "  isolated: sqrt(k / (m n^2)), the link alone with its proximal end fixed; carrying:\n"
           "  sqrt(k / M_ll), M_ll the l_i diagonal of M(q0) (m n^2 plus the mass of the links it\n"
           "  carries), every other coordinate held still\n";
  }
  out += "\n";

  const exodyn::sim::SimulationOptions& sim = cfg.simulation;
  out += "simulation: ";
  if (!cfg.simulation_given) out += "no block (exosim run needs simulation.t_end); defaults: ";
  if (cfg.has_t_end) out += "t_end " + shortestDecimal(sim.t_end) + " s, ";
  out += "dt_out " + shortestDecimal(sim.dt_out) + " s, " +
         exodyn::sim::integrationMethodName(sim.method) +
         (sim.method == exodyn::sim::SimulationOptions::Method::BDF ||
                  sim.method == exodyn::sim::SimulationOptions::Method::Adams
              ? std::string()
              : " order " + std::to_string(sim.order)) +
         ", rtol " +
         shortestDecimal(sim.rtol) + ", max_step " +
         (sim.max_step > 0 ? shortestDecimal(sim.max_step) + " s" : std::string("0 (no limit)")) + "\n";
  if (s.fastest >= 0) {
    const AxialMode& f = s.modes[static_cast<std::size_t>(s.fastest)];
    out += "  fastest axial period " + g6(f.period()) + " s (" + cfg.linkLabel(f.link) + "): " +
           g6(f.period() / sim.dt_out) + " output rows a period";
    if (sim.max_step > 0) out += ", max_step = " + g6(sim.max_step / f.period()) + " of it";
    out += "\n";
  }
  return out;
}

// ---- JSON ------------------------------------------------------------------------------

std::string json(const Summary& s) {
  const Config& cfg = *s.cfg;
  const exodyn::Model& m = cfg.model;
  const int n = cfg.nlinks();
  std::string links = "[";
  for (int i = 0; i < n; ++i) {
    const exodyn::Link& l = m.link(i);
    links += std::string(i ? "," : "") + "\n    {\"name\": " +
             JsonWriter::string(cfg.names[static_cast<std::size_t>(i)]) +
             ", \"parent\": " + JsonWriter::string(parentName(cfg, i)) +
             ", \"mass\": " + JsonWriter::number(l.mass) +
             ", \"com_ratio\": " + JsonWriter::number(l.com_ratio) +
             ", \"inertia\": " + JsonWriter::number(l.inertia) +
             ", \"rest_length\": " + JsonWriter::number(l.rest_length) +
             ", \"stiffness\": " + JsonWriter::number(l.stiffness) +
             ", \"damping\": " + JsonWriter::number(l.damping) +
             ", \"length\": " + JsonWriter::string(lengthModeName(cfg, i)) + "}";
  }
  links += n ? "\n  ]" : "]";
  std::vector<std::string> free_coords, prescribed_coords;
  const std::vector<std::string> names = cfg.coordinateNames();
  for (int k = 0; k < 3 * n; ++k) {
    const bool p = k >= 2 * n && prescribed(cfg, k - 2 * n);
    (p ? prescribed_coords : free_coords).push_back(names[static_cast<std::size_t>(k)]);
  }
  std::string modes = "[";
  for (std::size_t k = 0; k < s.modes.size(); ++k) {
    const AxialMode& a = s.modes[k];
    auto numberOrNull = [](double v) { return std::isfinite(v) ? JsonWriter::number(v) : "null"; };
    modes += std::string(k ? "," : "") + "\n    {\"link\": " + std::to_string(a.link + 1) +
             ", \"name\": " + JsonWriter::string(cfg.names[static_cast<std::size_t>(a.link)]) +
             ", \"stiffness\": " + JsonWriter::number(a.k) +
             ", \"isolated_mass\": " + JsonWriter::number(a.isolated_mass) +
             ", \"isolated_omega\": " + numberOrNull(a.isolated_omega) +
             ", \"isolated_hz\": " + numberOrNull(a.isolated_omega / (2 * kPi)) +
             ", \"mass\": " + JsonWriter::number(a.mass) + ", \"omega\": " + JsonWriter::number(a.omega) +
             ", \"hz\": " + JsonWriter::number(a.omega / (2 * kPi)) +
             ", \"period\": " + JsonWriter::number(a.period()) + "}";
  }
  modes += s.modes.empty() ? "]" : "\n  ]";
  // Each link's parent by number (links from 1, 0: the base).
  std::string parent_numbers = "[";
  for (int i = 0; i < n; ++i) parent_numbers += (i ? ", " : "") + std::to_string(m.parent(i) + 1);
  parent_numbers += "]";
  const exodyn::sim::SimulationOptions& sim = cfg.simulation;
  const Eigen::Vector3d g = cfg.chart.transpose() * m.gravity();  // in the user's world
  JsonObject o;
  o.add("valid", "true")
      .add("schema_version", std::to_string(cfg.schema_version))
      .add("n", std::to_string(n))
      .add("links", links)
      .add("parents", parent_numbers)
      .add("total_mass", JsonWriter::number(s.total_mass))
      .add("gravity", JsonWriter::array(Eigen::VectorXd(Eigen::Vector3d(g[0], g[1], g[2]))))
      .add("coordinates", JsonWriter::array(names))
      .add("free", JsonWriter::array(free_coords))
      .add("prescribed", JsonWriter::array(prescribed_coords))
      .add("state", JsonWriter::array(cfg.stateNames()))
      .add("axial_modes", modes)
      .add("fastest_axial_period",
           s.fastest >= 0 ? JsonWriter::number(s.modes[static_cast<std::size_t>(s.fastest)].period())
                          : "null")
      .add("dt_out", JsonWriter::number(sim.dt_out))
      .add("max_step", JsonWriter::number(sim.max_step))
      .add("t_end", cfg.has_t_end ? JsonWriter::number(sim.t_end) : "null")
      .add("warnings", JsonWriter::array(s.warnings));
  return o.str();
}

int runValidate(const ValidateArgs& args) {
  int rc = kExitOk;
  const std::optional<Config> cfg = loadConfigArgs(args.config, &rc);
  if (!cfg) return rc;
  if (args.config.print_config) return writeStdout(effectiveConfigYaml(*cfg));
  // What eval rejects (a vertical link, M not positive definite) is invalid here too.
  Diagnostics diag(cfg->source);
  const std::optional<EvalResult> ev = evaluate(*cfg, diag, evalOptionsFor(cfg->nlinks()));
  if (!ev) {
    diag.print(std::cerr);
    return kExitUsage;
  }
  const std::optional<double> max_output_arg = maxOutputOption(args.max_output, std::cerr);
  if (!max_output_arg) return kExitUsage;
  const double max_output = *max_output_arg;
  Summary s = summarize(*cfg, *ev);
  // What will surprise in exosim run, as it warns at its start (CSV assumed for the size).
  const double rows = cfg->has_t_end ? estimatedRows(cfg->simulation.t_end, cfg->simulation.dt_out) : 0.0;
  const double bytes = estimatedBytes(OutputFormat::Csv, estimatedColumns(*cfg), 6.0, rows);
  for (const std::string& w : runWarnings(*cfg, *ev, bytes, rows, max_output)) s.warnings.push_back(w);
  if (const int rc_out = writeStdout(args.format == "json" ? json(s) : text(s)); rc_out != kExitOk)
    return rc_out;
  for (const std::string& w : s.warnings) std::cerr << cfg->source << ": warning: " << w << '\n';
  return kExitOk;
}

}  // namespace

CommandAction addValidateCommand(CLI::App& app) {
  CLI::App* cmd = app.add_subcommand(
      "validate",
      "Check a config and print a summary: links, topology, degrees of freedom, axial natural "
      "frequencies");
  auto args = std::make_shared<ValidateArgs>();
  addConfigArgs(*cmd, args->config, ConfigArgsOptions{true, true});
  cmd->add_option("--format", args->format, "text (default) or json")
      ->check(CLI::IsMember({"text", "json"}));
  cmd->add_option("--max-output", args->max_output,
                  "warn when exosim run's trajectory (CSV) is estimated larger than SIZE, as run "
                  "--max-output (default 2G)")
      ->type_name("SIZE");
  cmd->footer(
      "On a good config: the summary on stdout, warnings (e.g. a dt_out that cannot resolve the "
      "fastest axial oscillation) on stderr, exit code 0. On a bad one: every error on stderr, "
      "nothing on stdout, exit code 2 (docs/config.md, \"exosim validate\").\n\n" +
      std::string(kExitCodesHelp));
  return [cmd, args]() { return cmd->parsed() ? runValidate(*args) : -1; };
}

}  // namespace exosim
