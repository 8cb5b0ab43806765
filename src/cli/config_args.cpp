#include "config_args.hpp"

#include <iostream>

#include "exit_codes.hpp"
#include "json.hpp"

namespace exosim {

void addConfigArgs(CLI::App& cmd, ConfigArgs& args, const ConfigArgsOptions& options) {
  CLI::Option* config =
      cmd.add_option("CONFIG", args.path, "the config file (YAML, docs/config.md); '-' reads stdin");
  if (options.required) config->required();
  cmd.add_option("--set", args.sets,
                 "override a value of the config: --set links[0].mass=2.5 (repeatable; "
                 "docs/config.md, \"Overrides\")")
      ->type_name("KEY.PATH=VALUE");
  if (options.print_config)
    cmd.add_flag("--print-config", args.print_config,
                 "print the effective config (defaults filled in, overrides applied) as YAML "
                 "and exit");
}

std::optional<Config> loadConfigArgs(const ConfigArgs& args, int* exit_code) {
  std::string text, error;
  if (!readTextFile(args.path, &text, &error, kMaxConfigFileSize, "a config file")) {
    std::cerr << "exosim: " << error << '\n';
    *exit_code = kExitIo;
    return std::nullopt;
  }
  const std::string source = args.path == "-" ? "<stdin>" : args.path;
  LoadOptions options;
  options.overrides = args.sets;
  LoadResult loaded = loadConfig(text, source, options);
  if (!loaded.ok()) {
    loaded.diagnostics.print(std::cerr);
    // Only files the config names that cannot be read (a table): 4, as for the config itself.
    *exit_code = loaded.diagnostics.onlyIo() ? kExitIo : kExitUsage;
    return std::nullopt;
  }
  return std::move(loaded.config);
}

namespace {

// --print-config (docs/config.md, "--print-config"): every key of the schema, defaults
// filled in, angles in rad, every number the shortest decimal that reads back as the same
// double, so that loading the text gives the same model, state and inputs bit for bit.

std::string num(double v) { return shortestDecimal(v); }
/// Names and file names: JSON's double-quoted strings are YAML's too.
std::string str(const std::string& s) { return JsonWriter::string(s); }

std::string signalYaml(const Config& cfg, const exodyn::Signal& s, const KeyPath& path) {
  switch (s.kind) {
    case exodyn::Signal::Kind::Constant: return num(s.offset);
    case exodyn::Signal::Kind::Sine:
      return "{sine: {offset: " + num(s.offset) + ", amplitude: " + num(s.amplitude) +
             ", omega: " + num(s.omega) + ", phase: " + num(s.phase) + "}}";
    case exodyn::Signal::Kind::Table: {
      const auto it = cfg.tables.find(path.str());
      // Every table signal of a loaded config has its source recorded (config.cpp readTable).
      const TableSource src = it != cfg.tables.end() ? it->second : TableSource{"?", 1.0};
      const bool cubic = s.table->interpolation() == exodyn::Table::Interpolation::Cubic;
      return "{table: {file: " + str(src.file) + ", interpolation: " +
             (cubic ? "cubic" : "linear") + ", periodic: " + (s.table->periodic() ? "true" : "false") +
             ", scale: " + num(src.scale) + "}}";
    }
  }
  return "0";
}

std::string torqueYaml(const Config& cfg, const exodyn::Torque& t, const KeyPath& path);

/// Link i's joint with its axes as vectors and its declared motors (`null`: none).
std::string jointYaml(const Config& cfg, int i) {
  const exodyn::Joint& j = cfg.joints.joint(i);
  const bool is_chart = exodyn::isChartJoint(j);
  const bool hinge = j.kind == exodyn::JointKind::Hinge;
  std::string y = "{type: ";
  if (is_chart) y += "chart";
  else if (hinge) y += "hinge, axis: " + vectorText(j.axis1) + ", rod: " + vectorText(j.rod_axis);
  else y += "universal, axes: [" + vectorText(j.axis1) + ", " + vectorText(j.axis2) + "], rod: " + vectorText(j.rod_axis);
  bool declared[2] = {false, false};
  for (const exodyn::MotionActuator& a : cfg.actuators)
    if (a.kind == exodyn::MotionActuator::Kind::JointMotor && a.link == i) declared[a.axis] = true;
  const KeyPath mp = Config::linkPath(i).key("joint").key("motor");
  const exodyn::LinkInputs& in = cfg.inputs[static_cast<std::size_t>(i)];
  if (hinge && declared[0]) {
    y += ", motor: " + torqueYaml(cfg, in.joint_motor[0], mp);
  } else if (!hinge && (declared[0] || declared[1])) {
    y += ", motor: [";
    for (std::size_t k = 0; k < 2; ++k)
      y += (k ? ", " : "") + (declared[k] ? torqueYaml(cfg, in.joint_motor[k], mp.index(k)) : std::string("null"));
    y += "]";
  }
  return y + "}";
}

std::string torqueYaml(const Config& cfg, const exodyn::Torque& t, const KeyPath& path) {
  if (t.kind == exodyn::Torque::Kind::Signal) return signalYaml(cfg, t.signal, path);
  return "{pd: {kp: " + num(t.kp) + ", kd: " + num(t.kd) +
         ", reference: " + signalYaml(cfg, t.signal, path.key("pd").key("reference")) + "}}";
}

}  // namespace

std::string effectiveConfigYaml(const Config& cfg) {
  const exodyn::Model& m = cfg.model;
  const int n = cfg.nlinks();
  std::string y, source = cfg.source;
  for (char& c : source)
    if (static_cast<unsigned char>(c) < 0x20) c = '?';  // the comment stays one line
  y += "# The effective config of " + source +
       " (exosim --print-config): every default filled in, --set overrides applied, angles "
       "in rad (docs/config.md).\n";
  y += "schema_version: " + std::to_string(cfg.schema_version) + "\n";
  y += "angles: rad\n";
  const Eigen::Vector3d g = cfg.chart.transpose() * m.gravity();  // in the user's world
  y += "gravity: [" + num(g[0]) + ", " + num(g[1]) + ", " + num(g[2]) + "]\n";
  if (cfg.chart_given)
    y += "chart: {pole: " + vectorText(cfg.chart.row(2).transpose()) + ", azimuth_zero: " + vectorText(cfg.chart.row(0).transpose()) +
         "}\n";
  y += "links:\n";
  for (int i = 0; i < n; ++i) {
    const exodyn::Link& l = m.link(i);
    const exodyn::LinkInputs& in = cfg.inputs[static_cast<std::size_t>(i)];
    const KeyPath lp = Config::linkPath(i);
    const bool prescribed = exodyn::lengthImposed(in.length_mode);  // or rigid
    y += "  - name: " + str(cfg.names[static_cast<std::size_t>(i)]) + "\n";
    y += "    parent: " + (l.parent == exodyn::kBase ? std::string("base")
                                                      : str(cfg.names[static_cast<std::size_t>(l.parent)])) + "\n";
    y += "    mass: " + num(l.mass) + "\n";
    y += "    inertia: " + num(l.inertia) + "\n";
    y += "    com_ratio: " + num(l.com_ratio) + "\n";
    y += "    rest_length: " + num(l.rest_length) + "\n";
    y += "    stiffness: " + num(l.stiffness) + "\n";
    y += "    damping: " + num(l.damping) + "\n";
    if (in.length_mode == exodyn::LengthMode::Rigid)
      y += "    length: {mode: rigid}\n";
    else if (prescribed)
      y += "    length: {mode: prescribed, delta: " +
           signalYaml(cfg, in.delta_length, lp.key("length").key("delta")) + "}\n";
    else
      y += "    length: {mode: elastic}\n";
    y += "    initial: {phi: " + num(cfg.q[m.idxPhi(i)]) + ", psi: " + num(cfg.q[m.idxPsi(i)]);
    if (!prescribed) y += ", length: " + num(cfg.q[m.idxLength(i)]);
    y += ", phi_rate: " + num(cfg.qd[m.idxPhi(i)]) + ", psi_rate: " + num(cfg.qd[m.idxPsi(i)]);
    if (!prescribed) y += ", length_rate: " + num(cfg.qd[m.idxLength(i)]);
    y += "}\n";
    const KeyPath fp = lp.key("force");
    y += "    force:\n";
    y += "      phi: " + torqueYaml(cfg, in.torque_phi, fp.key("phi")) + "\n";
    y += "      psi: " + torqueYaml(cfg, in.torque_psi, fp.key("psi")) + "\n";
    if (!prescribed) y += "      axial: " + signalYaml(cfg, in.axial_force, fp.key("axial")) + "\n";
    if (cfg.joints_given) y += "    joint: " + jointYaml(cfg, i) + "\n";
  }
  if (!cfg.external_forces.empty()) {
    y += "external_forces:\n";
    for (std::size_t e = 0; e < cfg.external_forces.size(); ++e) {
      const exodyn::ExternalForce& f = cfg.external_forces[e];
      const KeyPath ep = KeyPath().key("external_forces").index(e).key("force");
      y += "  - {link: " + str(cfg.names[static_cast<std::size_t>(f.link)]) + ", at: " + num(f.at) + ", force: [";
      for (std::size_t k = 0; k < 3; ++k) y += (k ? ", " : "") + signalYaml(cfg, f.force[k], ep.index(k));
      y += "]}\n";
    }
  }
  const exodyn::sim::SimulationOptions& sim = cfg.simulation;
  y += "simulation:\n";
  if (cfg.has_t_end) y += "  t_end: " + num(sim.t_end) + "\n";
  y += "  dt_out: " + num(sim.dt_out) + "\n";
  y += std::string("  method: ") + exodyn::sim::integrationMethodName(sim.method) + "\n";
  if (sim.order != exodyn::sim::SimulationOptions().order) y += "  order: " + std::to_string(sim.order) + "\n";
  y += "  rtol: " + num(sim.rtol) + "\n";
  if (sim.atol_vector.empty()) {
    y += "  atol: " + num(sim.atol) + "\n";
  } else {
    y += "  atol: [";
    for (std::size_t k = 0; k < sim.atol_vector.size(); ++k) y += (k ? ", " : "") + num(sim.atol_vector[k]);
    y += "]\n";
  }
  y += "  max_step: " + num(sim.max_step) + "\n";
  y += "  max_steps: " + std::to_string(sim.max_steps) + "\n";
  y += "  cos_psi_margin: " + num(sim.cos_psi_margin) + "\n";
  y += "  length_margin: " + num(sim.length_margin) + "\n";
  return y;
}

}  // namespace exosim
