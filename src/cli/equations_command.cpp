// exosim equations (docs/equations.md): the equations of motion of a topology in symbols.
#include <iostream>
#include <memory>
#include <optional>
#include <string>

#include "commands.hpp"
#include "config_args.hpp"
#include "equations.hpp"
#include "exit_codes.hpp"
#include "output_file.hpp"

namespace exosim {

namespace {

struct EquationsArgs {
  ConfigArgs config;
  int links = 0;
  std::string parents, format = "text", gravity, output = "-";
  bool fragment = false;
  CLI::Option *links_opt = nullptr, *parents_opt = nullptr, *gravity_opt = nullptr;
};

int usage(const std::string& message) {
  std::cerr << "exosim equations: " << message << "\nRun with --help for more information.\n";
  return kExitUsage;
}

int runEquations(const EquationsArgs& a) {
  const bool has_config = !a.config.path.empty();
  const bool has_links = a.links_opt->count() > 0, has_parents = a.parents_opt->count() > 0;
  if (int(has_config) + int(has_links) + int(has_parents) != 1)
    return usage(std::string(has_config || has_links || has_parents ? "give only one of" : "give one of") +
                 " CONFIG, --links N or --parents P");
  if (!a.config.sets.empty() && !has_config) return usage("--set needs a CONFIG to change");
  EquationsFormat format{};
  if (!parseEquationsFormat(a.format, &format))
    return usage("--format must be text, latex, markdown or sympy, found '" + a.format + "'");
  if (a.fragment && format != EquationsFormat::Latex) return usage("--fragment goes with --format latex");

  EquationsSystem system;
  if (has_links) {
    if (a.links < 1 || a.links > kEquationsMaxLinks)
      return usage("--links must be 1.." + std::to_string(kEquationsMaxLinks) + ", found " + std::to_string(a.links));
    system = chainSystem(a.links);
  } else if (has_parents) {
    std::vector<int> parents;
    std::string error;
    if (!parseParentsOption(a.parents, &parents, &error)) return usage(error);
    system = chainSystem(static_cast<int>(parents.size()));
    system.parents = parents;
    system.origin = "--parents " + a.parents;
  } else {
    int rc = kExitOk;
    const std::optional<Config> cfg = loadConfigArgs(a.config, &rc);
    if (!cfg) return rc;
    if (cfg->nlinks() > kEquationsMaxLinks)
      return usage("the config has " + std::to_string(cfg->nlinks()) + " links; at most " +
                   std::to_string(kEquationsMaxLinks) + " are printed");
    system = systemFromConfig(*cfg, a.config.path == "-" ? "<stdin>" : a.config.path);
  }
  if (a.gravity_opt->count() > 0) {
    std::string error;
    if (!parseGravityOption(a.gravity, &system.gravity, &error)) return usage(error);
    system.has_gravity_value = false;  // the config's value no longer describes it
  }

  const std::string text = printEquations(system, format, a.fragment);
  OutputFile out;
  std::string error;
  if (!out.open(a.output, &error) || !out.write(text) || !out.commit(&error)) {
    if (error.empty()) out.commit(&error);
    std::cerr << "exosim: " << error << '\n';
    return kExitIo;
  }
  return kExitOk;
}

}  // namespace

CommandAction addEquationsCommand(CLI::App& app) {
  CLI::App* cmd = app.add_subcommand(
      "equations",
      "Print the equations of motion of a topology in symbols: every element of the paper's "
      "matrix form (13)-(15) in closed form, and the equations written out (docs/equations.md)");
  auto a = std::make_shared<EquationsArgs>();
  addConfigArgs(*cmd, a->config, ConfigArgsOptions{false, false});
  a->links_opt = cmd->add_option("--links", a->links,
                                 "a chain of N links (1.." + std::to_string(kEquationsMaxLinks) +
                                     "), each with a spring and a damper")
                     ->type_name("N");
  a->parents_opt = cmd->add_option("--parents", a->parents,
                                   "a tree: the parent of each link, 1-based, 0 for the base, each an "
                                   "earlier link (two legs from a hip: 0,1,2,0,4,5)")
                       ->type_name("P");
  a->links_opt->excludes(a->parents_opt);
  cmd->add_option("--format", a->format, "text (Unicode, the default), latex (a complete document), "
                                         "markdown ($...$ math) or sympy (a Python script for SymPy)")
      ->type_name("F");
  cmd->add_flag("--fragment", a->fragment, "with --format latex: the body only, without preamble (needs amsmath)");
  a->gravity_opt = cmd->add_option("--gravity", a->gravity,
                                   "the direction of g in symbols: -z (the default without CONFIG), +z, -x, +x, "
                                   "-y, +y (one symbol g), vector (g_x, g_y, g_z) or none; with CONFIG the "
                                   "default is the config's direction")
                       ->type_name("DIR");
  cmd->add_option("-o,--output", a->output, "write to FILE (atomically) instead of stdout")->type_name("FILE");
  cmd->footer(
      "Exactly one of CONFIG, --links or --parents. With CONFIG, the topology, link names, gravity "
      "direction, and which links have a spring (stiffness != 0), a damper (damping != 0) or a "
      "prescribed length come from the config; the parameters stay symbols.\n"
      "Prints the system, the mass coefficients, the matrix form (13)-(15), every nonzero element "
      "of A, B, C (the mass matrix), D, E, G, H, F (velocity terms), K (gravity), S (springs) and R "
      "(dampers) with the rule of docs/model.md it comes from, then the equations written out.\n"
      "Symbols: phi_i, psi_i, l_i and their rates; m_i, n_i (com_ratio), I_i, l0_i, k_i, c_i; the mass "
      "coefficients mu_ii and gamma_i are defined first, in closed form.\n\n" +
      std::string(kExitCodesHelp));
  return [cmd, a]() { return cmd->parsed() ? runEquations(*a) : -1; };
}

}  // namespace exosim
