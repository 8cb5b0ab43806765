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

int runEval(const ConfigArgs& args) {
  int rc = kExitOk;
  const std::optional<Config> cfg = loadConfigArgs(args, &rc);
  if (!cfg) return rc;
  if (args.print_config) return writeStdout(effectiveConfigYaml(*cfg));
  Diagnostics diag(cfg->source);
  const auto result = evaluate(*cfg, diag);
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
  auto args = std::make_shared<ConfigArgs>();
  addConfigArgs(*cmd, *args, ConfigArgsOptions{true, true});
  cmd->footer(
      "Output: {\"n\", \"coordinates\", \"q\", \"qd\", \"M\", \"coriolis\", \"gravity\", "
      "\"elastic\", \"damping\", \"Q\", \"qdd\", \"kinetic_energy\", \"potential_energy\"};\n"
      "vectors in the block order [phi_1..phi_n, psi_1..psi_n, l_1..l_n].\n\n" +
      std::string(kExitCodesHelp));
  return [cmd, args]() { return cmd->parsed() ? runEval(*args) : -1; };
}

}  // namespace exosim
