// exosim — the command-line simulator of exodyn (docs/config.md).
#include <CLI/CLI.hpp>
#include <Eigen/Core>

#include <algorithm>
#include <csignal>
#include <cstdlib>
#include <new>
#include <stdexcept>
#include <iostream>
#include <string>
#include <vector>

#include <exodyn/version.hpp>
#ifdef EXOSIM_WITH_RUN
#include <sundials/sundials_config.h>
#endif

#include "commands.hpp"
#include "diagnostics.hpp"
#include "exit_codes.hpp"
#include "signals.hpp"

#ifndef EXOSIM_YAML_CPP_VERSION
#define EXOSIM_YAML_CPP_VERSION "unknown"
#endif

namespace {

std::string versionText() {
  return std::string("exosim ") + EXODYN_VERSION_STRING + "\n" +   //
         "exodyn " + EXODYN_VERSION_STRING + "\n" +                //
         "Eigen " + std::to_string(EIGEN_WORLD_VERSION) + "." +    //
         std::to_string(EIGEN_MAJOR_VERSION) + "." + std::to_string(EIGEN_MINOR_VERSION) + "\n" +
         "yaml-cpp " + EXOSIM_YAML_CPP_VERSION + "\n" +  //
#ifdef EXOSIM_WITH_RUN
         "SUNDIALS " + SUNDIALS_VERSION + "\n" +  //
#endif
         "CLI11 " + CLI11_VERSION;
}

#if defined(__GNUC__)
// Before main and the static constructors of the other files (CLI11's, yaml-cpp's), to
// make the window small in which a signal still has its default action (while the system
// loads exosim, before any of its code runs: then it dies of the signal, writing nothing).
__attribute__((constructor(101))) void installSignalHandlersEarly() { exosim::installSignalHandlers(); }
#endif

}  // namespace

int main(int argc, char** argv) {
  // First: SIGINT/SIGTERM end exosim at any moment with their message and exit code, and
  // beyond a file size limit (`ulimit -f`) a write fails with EFBIG (exit 4, temporary
  // removed) instead of SIGXFSZ killing exosim (signals.hpp).
  exosim::installSignalHandlers();
  CLI::App app{
      "exosim: the equations of motion of spatial rod systems with links of variable length "
      "(exodyn)",
      "exosim"};
  app.set_version_flag("--version", versionText(), "Print the versions of exosim and its libraries");
  app.require_subcommand(1);
  app.footer(std::string("Run 'exosim SUBCOMMAND --help' for a subcommand's options.\n\n") +
             exosim::kExitCodesHelp);

  // One entry per subcommand, in the order --help lists them.
  const std::vector<exosim::CommandAction> commands = {
#ifdef EXOSIM_WITH_RUN
      exosim::addRunCommand(app),
#endif
      exosim::addEvalCommand(app),
      exosim::addValidateCommand(app),
      exosim::addEquationsCommand(app),
      exosim::addTemplateCommand(app),
      exosim::addInverseCommand(app),
      exosim::addAnimateCommand(app),
#ifdef EXOSIM_WITH_RUN
      exosim::addSweepCommand(app),
#endif
  };

  // CLI11 would call an unknown subcommand a missing one; name it, with a suggestion.
  if (argc > 1 && argv[1][0] != '-') {
    std::vector<std::string> names;
    for (const CLI::App* sub : app.get_subcommands({})) names.push_back(sub->get_name());
    const std::string word = argv[1];
    if (std::find(names.begin(), names.end(), word) == names.end()) {
      std::string msg = "exosim: unknown subcommand '" + word + "'";
      const std::string guess = exosim::didYouMean(word, names);
      if (!guess.empty()) msg += "; did you mean '" + guess + "'?";
      std::cerr << msg << "\nRun with --help for more information.\n";
      return exosim::kExitUsage;
    }
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // --help and --version print to stdout and succeed; any other parse error is bad usage.
    return app.exit(e) == 0 ? exosim::kExitOk : exosim::kExitUsage;
  }
  try {
#ifdef EXOSIM_FAULT_INJECTION  // the test binary exosim_fault only (src/cli/CMakeLists.txt)
    if (std::getenv("EXOSIM_INJECT_FAULT")) throw std::logic_error("fault injected by EXOSIM_INJECT_FAULT");
#endif
    for (const auto& run : commands) {
      const int rc = run();
      if (rc >= 0) return rc;
    }
  } catch (const std::bad_alloc&) {
    // Not a bug: the input (a model, a table, a run) is larger than the memory allowed.
    std::cerr << "exosim: out of memory: the input is too large for the memory available "
                 "(ulimit -v, the machine's RAM); nothing was written\n";
    return exosim::kExitLimit;
  } catch (const std::exception& e) {
    std::cerr << "exosim: internal error: " << e.what() << '\n';
    return exosim::kExitInternal;
  }
  return exosim::kExitUsage;
}
