// exosim validate (docs/config.md). TODO: being written (issue 4).
#include "commands.hpp"
#include "exit_codes.hpp"

namespace exosim {

CommandAction addValidateCommand(CLI::App& app) {
  CLI::App* cmd = app.add_subcommand("validate", "(not yet implemented)");
  return [cmd]() { return cmd->parsed() ? kExitInternal : -1; };
}

}  // namespace exosim
