// exosim — the arguments every config-reading subcommand shares (docs/config.md,
// "Overrides (--set)", "--print-config"): the CONFIG positional, `--set key.path=value`
// overrides and, where the command offers it, `--print-config`. One place, so that `eval`,
// `run`, `validate` and `equations` read a config exactly the same way.
#pragma once

#include <CLI/CLI.hpp>

#include <optional>
#include <string>
#include <vector>

#include "config.hpp"

namespace exosim {

struct ConfigArgs {
  std::string path;               ///< the CONFIG positional ("-": standard input)
  std::vector<std::string> sets;  ///< `--set key.path=value`, in command-line order
  bool print_config = false;      ///< `--print-config` (only where offered)
};

struct ConfigArgsOptions {
  bool required = true;       ///< CONFIG must be given (false for `equations`, which has --links)
  bool print_config = false;  ///< offer `--print-config`
};

/// Adds CONFIG, --set and (optionally) --print-config to `cmd`, bound to `args`.
void addConfigArgs(CLI::App& cmd, ConfigArgs& args, const ConfigArgsOptions& options = {});

/// Reads and loads `args.path` with the `--set` overrides applied. On failure prints the
/// messages to stderr, sets `*exit_code` (kExitIo: unreadable file, kExitUsage: bad
/// config or bad --set) and returns nullopt.
std::optional<Config> loadConfigArgs(const ConfigArgs& args, int* exit_code);

/// The effective config as YAML, every default filled in, loadable again by loadConfig
/// with the same result (`--print-config`).
std::string effectiveConfigYaml(const Config& config);

}  // namespace exosim
