#include "config_args.hpp"

#include <iostream>

#include "exit_codes.hpp"

namespace exosim {

void addConfigArgs(CLI::App& cmd, ConfigArgs& args, const ConfigArgsOptions& options) {
  CLI::Option* config =
      cmd.add_option("CONFIG", args.path, "the config file (YAML, docs/config.md); '-' reads stdin");
  if (options.required) config->required();
  cmd.add_option("--set", args.sets,
                 "override a value of the config: --set links[0].mass=2.5 (repeatable; "
                 "docs/config.md, \"Overrides\")")
      ->type_name("KEY.PATH=VALUE");
  if (options.print_config)
    cmd.add_flag("--print-config", args.print_config,
                 "print the effective config (defaults filled in, overrides applied) as YAML "
                 "and exit");
}

std::optional<Config> loadConfigArgs(const ConfigArgs& args, int* exit_code) {
  std::string text, error;
  if (!readTextFile(args.path, &text, &error)) {
    std::cerr << "exosim: " << error << '\n';
    *exit_code = kExitIo;
    return std::nullopt;
  }
  const std::string source = args.path == "-" ? "<stdin>" : args.path;
  LoadOptions options;
  options.overrides = args.sets;
  LoadResult loaded = loadConfig(text, source, options);
  if (!loaded.ok()) {
    loaded.diagnostics.print(std::cerr);
    *exit_code = kExitUsage;
    return std::nullopt;
  }
  return std::move(loaded.config);
}

std::string effectiveConfigYaml(const Config& /*config*/) {
  return "# --print-config: not yet implemented\n";  // TODO(helper: config features)
}

}  // namespace exosim
