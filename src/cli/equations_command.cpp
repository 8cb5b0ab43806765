// exosim equations (docs/config.md). TODO: being written (issue 4).
#include "commands.hpp"
#include "exit_codes.hpp"

namespace exosim {

CommandAction addEquationsCommand(CLI::App& app) {
  CLI::App* cmd = app.add_subcommand("equations", "(not yet implemented)");
  return [cmd]() { return cmd->parsed() ? kExitInternal : -1; };
}

}  // namespace exosim
