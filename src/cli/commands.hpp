// exosim — the subcommands. Each adds itself to the CLI11 app and returns an exit code
// (exit_codes.hpp). `eval` now; issue 3/4 add `run`, `validate`, `equations`, `template`
// as further add*Command functions.
#pragma once

#include <CLI/CLI.hpp>

#include <functional>

namespace exosim {

/// A subcommand's action, run after parsing when the subcommand was given.
using CommandAction = std::function<int()>;

CommandAction addEvalCommand(CLI::App& app);

}  // namespace exosim
