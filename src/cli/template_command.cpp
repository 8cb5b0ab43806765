// exosim template: writes a commented starter config, a chain of N links (docs/config.md,
// "exosim template").
#include <sys/stat.h>

#include <iostream>
#include <memory>
#include <string>

#include "commands.hpp"
#include "exit_codes.hpp"
#include "output_file.hpp"

namespace exosim {

namespace {

struct TemplateArgs {
  std::string output = "-";
  int links = 2;
  bool force = false;
};

/// The config. Each link hangs from its parent (a z-up world, the chart's pole along y, phi = pi), the first
/// one swung out by 0.3 rad, so that `exosim run` on it shows a swinging elastic chain.
std::string templateText(int n) {
  std::string t;
  t += "# A starter config for exosim, written by `exosim template --links " + std::to_string(n) +
       "`: a chain of " + std::to_string(n) + (n == 1 ? " link" : " links") +
       " hanging\n"
       "# from the fixed point O and swinging. Every key is described in docs/config.md; the\n"
       "# comments give each key's unit, default and range. Units are SI (kg, m, s, N, N m;\n"
       "# angles in rad unless `angles: deg`).\n"
       "#\n"
       "#   exosim validate this.yaml     # check it; links, topology, DOF, axial frequencies\n"
       "#   exosim eval this.yaml         # the terms of M(q) q'' + h(q, q') = Q at the initial state\n"
       "#   exosim run this.yaml -o run.csv --summary run.json\n"
       "#   exosim run this.yaml --set links[0].mass=3 -o m3.csv   # a quick variation\n"
       "\n"
       "schema_version: 1          # the config format (default 1; this exosim reads 1)\n"
       "angles: rad                # rad (default) or deg: the unit of initial phi, psi (and their\n"
       "                           # rates, per s), PD references and sine phases\n"
       "gravity: [0, 0, -9.81]     # m/s^2, default [0, 0, -9.81]: a z-up world\n"
       "chart: {pole: y, azimuth_zero: z}  # where phi, psi are measured from (default pole z,\n"
       "                           # azimuth_zero x): with the pole along y a hanging link has\n"
       "                           # phi = pi, psi = 0, far from psi = +-pi/2 where the angles are\n"
       "                           # singular (docs/config.md, \"The angle chart\")\n"
       "\n"
       "links:                     # required, at least one; a link's parent comes before it\n";
  for (int i = 0; i < n; ++i) {
    const std::string k = std::to_string(i + 1);
    const bool first = i == 0;
    t += "  - name: link" + k + "            # default link1, link2, ... (its position); unique, not 'base'\n";
    if (first)
      t += "    parent: base           # 'base' (the fixed point O) or an earlier link's name;\n"
           "                           # default: the previous link (base for the first)\n";
    else
      t += "    parent: link" + std::to_string(i) + "          # the previous link: a chain (the default)\n";
    t += "    mass: 2.0              # kg, required, > 0\n"
         "    inertia: 0.03          # kg m^2, required, >= 0: transverse, about the COM\n"
         "    com_ratio: 0.5         # required, in [0, 1]: the COM lies at com_ratio * l from the\n"
         "                           # proximal joint\n"
         "    rest_length: 0.4       # m, required, > 0: the unstretched length l0\n"
         "    stiffness: 1.0e4       # N/m, default 0, >= 0: the axial spring, force k (l - l0)\n"
         "    damping: 20.0          # N s/m, default 0, >= 0: the axial damper, force c l'\n";
    if (first)
      t += "    length: {mode: elastic}  # default: l is a degree of freedom (spring, damper, force.axial);\n"
           "                           # {mode: prescribed, delta: SIGNAL} imposes l = rest_length + delta(t)\n"
           "                           # [m] (the template writes no key that mode forbids: switching\n"
           "                           # needs no other edit)\n";
    else
      t += "    length: {mode: elastic}  # the default\n";
    t += "    initial:               # the state at t = 0 (defaults: 0; length: rest_length)\n";
    t += std::string("      phi: ") + (first ? "2.84159" : "3.14159") +
         "         # rad: azimuth, from x in the x-y plane" + (first ? " (pi - 0.3: swung out)" : " (pi: hanging)") + "\n";
    t += "      psi: 0.0             # rad: elevation above the x-y plane\n"
         "      phi_rate: 0.0        # rad/s\n"
         "      psi_rate: 0.0        # rad/s\n";
    if (first)
      t += "      # length: 0.4        # m, > 0, default rest_length; and length_rate (m/s, default 0):\n"
           "                           # elastic links only, so left to their defaults here\n";
    if (first)
      t += "    force:                 # the generalized forces (default 0), each a SIGNAL:\n"
           "                           #   a number; {sine: {offset: 0, amplitude: A, omega: W, phase: 0}};\n"
           "                           #   {table: {file: f.csv, interpolation: linear, periodic: false,\n"
           "                           #   scale: 1}} (rows: time [s], value); and, for phi and psi, a PD\n"
           "                           #   motor {pd: {kp: 50, kd: 5, reference: SIGNAL [rad]}}\n"
           "      phi: 0.0             # N m, on phi (not a joint torque: phi is absolute)\n"
           "      psi: 0.0             # N m, on psi\n"
           "      # axial: 0.0         # N, along the link (elastic links only; default 0)\n";
    else
      t += "    force: {phi: 0.0, psi: 0.0}   # N m, N m\n";
  }
  t += "\n"
       "simulation:                 # the settings of exosim run (eval and validate check them)\n"
       "  t_end: 2.0                # s, > 0, required by exosim run\n"
       "  dt_out: 0.01              # s, > 0, default 0.01: the CSV rows are at t = k dt_out\n"
       "  method: bdf               # bdf (default; stiff axial springs), adams, erk (explicit\n"
       "                            # Runge-Kutta of `order` 5 or 8) or auto (bdf or adams)\n"
       "  rtol: 1.0e-8              # > 0, default 1e-8: relative tolerance\n"
       "  atol: 1.0e-10             # > 0, default 1e-10, or a list with one per state component\n"
       "                            # (exosim validate lists them)\n"
       "  max_step: 0.0             # s, >= 0, default 0: no limit\n"
       "  max_steps: 10000000       # >= 1, default 1e7: the step budget of the run\n"
       "  cos_psi_margin: 0.001     # in [0, 1), default 1e-3: stop when |cos psi| of a link falls to it\n"
       "  length_margin: 0.01       # in [0, 1), default 0.01: stop when a length falls to this\n"
       "                            # fraction of its rest_length\n";
  return t;
}

int runTemplate(const TemplateArgs& args) {
  const std::string text = templateText(args.links);
  if (args.output == "-") return writeStdout(text);
  struct stat st {};
  if (!args.force && ::lstat(args.output.c_str(), &st) == 0) {
    std::cerr << "exosim: cannot write '" << args.output
              << "': the file exists (--force overwrites it)\n";
    return kExitIo;
  }
  OutputFile out;
  std::string error;
  // Without --force, the commit refuses to replace a file that appeared meanwhile.
  if (!out.open(args.output, &error) || (out.write(text), !out.commit(&error, args.force))) {
    std::cerr << "exosim: " << error << '\n';
    return kExitIo;
  }
  return kExitOk;
}

}  // namespace

CommandAction addTemplateCommand(CLI::App& app) {
  CLI::App* cmd = app.add_subcommand(
      "template", "Write a commented starter config: a chain of links, every section with its units and defaults");
  auto args = std::make_shared<TemplateArgs>();
  cmd->add_option("-o,--output", args->output,
                  "the file to write (default: standard output, also '-'); written to a temporary "
                  "file and renamed into place; an existing file is kept unless --force");
  cmd->add_option("--links", args->links, "the number of links of the chain (default 2)")
      ->check(CLI::Range(1, 1000));
  cmd->add_flag("--force", args->force, "overwrite an existing output file");
  cmd->footer("An existing output file without --force: exit code 4, the file untouched "
              "(docs/config.md, \"exosim template\").\n\n" +
              std::string(kExitCodesHelp));
  return [cmd, args]() { return cmd->parsed() ? runTemplate(*args) : -1; };
}

}  // namespace exosim
