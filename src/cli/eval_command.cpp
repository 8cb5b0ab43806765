#include <iostream>
#include <memory>
#include <optional>
#include <string>

#include "commands.hpp"
#include "config_args.hpp"
#include "eval.hpp"
#include "exit_codes.hpp"
#include "output_file.hpp"

namespace exosim {

namespace {

struct EvalArgs {
  ConfigArgs config;
  bool mass_matrix = false;  ///< --mass-matrix: M also above kEvalDenseLinks links
};

int runEval(const EvalArgs& eval_args) {
  const ConfigArgs& args = eval_args.config;
  int rc = kExitOk;
  const std::optional<Config> cfg = loadConfigArgs(args, &rc);
  if (!cfg) return rc;
  if (args.print_config) return writeStdout(effectiveConfigYaml(*cfg));
  Diagnostics diag(cfg->source);
  const auto result = evaluate(*cfg, diag, evalOptionsFor(cfg->nlinks(), eval_args.mass_matrix));
  if (!result) {
    diag.print(std::cerr);
    return kExitUsage;
  }
  return writeStdout(evalJson(*result));
}

}  // namespace

CommandAction addEvalCommand(CLI::App& app) {
  CLI::App* cmd = app.add_subcommand(
      "eval",
      "Print the terms of the equations of motion M(q) qdd + h(q, qd) = Q at the config's "
      "initial state, as one JSON object on stdout");
  auto args = std::make_shared<EvalArgs>();
  addConfigArgs(*cmd, args->config, ConfigArgsOptions{true, true});
  cmd->add_flag("--mass-matrix", args->mass_matrix,
                "print the dense mass matrix M also for a model of more than " +
                    std::to_string(kEvalDenseLinks) + " links (3n x 3n numbers; above that size "
                    "\"M\" is null by default and everything else is computed in O(n))");
  cmd->footer(
      "Output: {\"n\", \"coordinates\", \"q\", \"qd\", \"M\", \"coriolis\", \"gravity\", "
      "\"elastic\", \"damping\", \"Q\", \"qdd\", \"kinetic_energy\", \"potential_energy\"};\n"
      "vectors in the block order [phi_1..phi_n, psi_1..psi_n, l_1..l_n]; \"M\" is null above " +
      std::to_string(kEvalDenseLinks) + " links unless --mass-matrix.\n\n" +
      std::string(kExitCodesHelp));
  return [cmd, args]() { return cmd->parsed() ? runEval(*args) : -1; };
}

}  // namespace exosim
