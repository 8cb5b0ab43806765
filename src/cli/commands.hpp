// exosim — the subcommands. Each adds itself to the CLI11 app and returns an exit code
// (exit_codes.hpp).
#pragma once

#include <CLI/CLI.hpp>

#include <functional>

namespace exosim {

/// A subcommand's action, run after parsing when the subcommand was given.
using CommandAction = std::function<int()>;

CommandAction addEvalCommand(CLI::App& app);
CommandAction addValidateCommand(CLI::App& app);
CommandAction addEquationsCommand(CLI::App& app);
CommandAction addTemplateCommand(CLI::App& app);
/// `inverse`: inverse dynamics of a motion, the actuators' efforts and sizing (docs/config.md).
CommandAction addInverseCommand(CLI::App& app);
/// `animate`: the HTML viewer of a run, its GIF/MP4/PNG export (docs/viewer.md).
CommandAction addAnimateCommand(CLI::App& app);
#ifdef EXOSIM_WITH_RUN
/// `run` (needs exodyn::sim, i.e. SUNDIALS).
CommandAction addRunCommand(CLI::App& app);
/// `sweep`: a design study over many runs (docs/sweep.md; needs exodyn::sim).
CommandAction addSweepCommand(CLI::App& app);
#endif

}  // namespace exosim
