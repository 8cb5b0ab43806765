// exosim template (docs/config.md). TODO: being written (issue 4).
#include "commands.hpp"
#include "exit_codes.hpp"

namespace exosim {

CommandAction addTemplateCommand(CLI::App& app) {
  CLI::App* cmd = app.add_subcommand("template", "(not yet implemented)");
  return [cmd]() { return cmd->parsed() ? kExitInternal : -1; };
}

}  // namespace exosim
