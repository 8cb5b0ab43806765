#include <iostream>
#include <memory>
#include <string>

#include "commands.hpp"
#include "config.hpp"
#include "eval.hpp"
#include "exit_codes.hpp"

namespace exosim {

namespace {

int runEval(const std::string& path) {
  std::string text, error;
  if (!readTextFile(path, &text, &error)) {
    std::cerr << "exosim: " << error << '\n';
    return kExitIo;
  }
  const std::string source = path == "-" ? "<stdin>" : path;
  const LoadResult loaded = loadConfig(text, source);
  if (!loaded.ok()) {
    loaded.diagnostics.print(std::cerr);
    return kExitUsage;
  }
  Diagnostics diag(source);
  const auto result = evaluate(*loaded.config, diag);
  if (!result) {
    diag.print(std::cerr);
    return kExitUsage;
  }
  std::cout << evalJson(*result) << std::flush;
  if (!std::cout) {
    std::cerr << "exosim: cannot write to standard output\n";
    return kExitIo;
  }
  return kExitOk;
}

}  // namespace

CommandAction addEvalCommand(CLI::App& app) {
  CLI::App* cmd = app.add_subcommand(
      "eval",
      "Print the terms of the equations of motion M(q) qdd + h(q, qd) = Q at the config's "
      "initial state, as one JSON object on stdout");
  auto path = std::make_shared<std::string>();
  cmd->add_option("CONFIG", *path, "the config file (YAML, docs/config.md); '-' reads stdin")
      ->required();
  cmd->footer(
      "Output: {\"n\", \"coordinates\", \"q\", \"qd\", \"M\", \"coriolis\", \"gravity\", "
      "\"elastic\", \"damping\", \"Q\", \"qdd\", \"kinetic_energy\", \"potential_energy\"};\n"
      "vectors in the block order [phi_1..phi_n, psi_1..psi_n, l_1..l_n].\n\n" +
      std::string(kExitCodesHelp));
  return [cmd, path]() { return cmd->parsed() ? runEval(*path) : -1; };
}

}  // namespace exosim
