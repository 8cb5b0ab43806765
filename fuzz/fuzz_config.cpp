// libFuzzer target: exosim's config loader on arbitrary text (tools/ci/fuzz.sh runs it).
//
// The text goes through what `exosim eval` does with a file: exosim::loadConfig (yaml-cpp,
// the schema, every check), the formatting of every diagnostic, and, for a config that
// loads, the evaluation of the equations and its JSON. Beyond the sanitizers' findings
// (crash, leak, undefined behaviour), a broken promise of the loader aborts:
//   * a config that does not load has at least one diagnostic (no silent failure);
//   * a config that loads passes exodyn::validate and has a finite state of 3n entries;
//   * its --print-config form (effectiveConfigYaml) loads again.
// Leading lines `#set KEY.PATH=VALUE` (YAML comments) become `--set` overrides, so the
// override parser is fuzzed with the same inputs.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <optional>
#include <string>

#include <exodyn/validate.hpp>

#include "fuzz_common.hpp"
#include "config.hpp"
#include "config_args.hpp"
#include "eval.hpp"

const char* const exofuzz::kFuzzerName = "fuzz_config";

namespace {
using exofuzz::broken;
using exofuzz::validUtf8;
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  exosim::LoadOptions options;
  for (std::size_t at = 0; text.compare(at, 5, "#set ") == 0;) {
    const std::size_t end = text.find('\n', at);
    options.overrides.push_back(text.substr(at + 5, end == std::string::npos ? end : end - at - 5));
    if (end == std::string::npos) break;
    at = end + 1;
  }
  const exosim::LoadResult r = exosim::loadConfig(text, "fuzz.yaml", options);
  for (const std::string& line : r.diagnostics.lines()) {
    if (line.empty()) broken("an empty diagnostic");
    if (!validUtf8(line)) broken("a diagnostic that is not UTF-8 (a key's bytes echoed raw)");
  }
  if (!r.ok()) {
    if (r.diagnostics.empty()) broken("the config did not load, and nothing says why");
    return 0;
  }
  const exosim::Config& c = *r.config;
  const long nq = 3L * c.nlinks();
  if (c.nlinks() < 1) broken("a loaded config without links");
  if (c.q.size() != nq || c.qd.size() != nq || c.Q.size() != nq) broken("state sizes != 3n");
  if (!c.q.allFinite() || !c.qd.allFinite() || !c.Q.allFinite()) broken("a non-finite state");
  if (!exodyn::validate(c.model).empty()) broken("a loaded model that exodyn::validate rejects");

  if (!exosim::loadConfig(exosim::effectiveConfigYaml(c), "printed.yaml").ok())
    broken("the --print-config form of a loaded config does not load");

  exosim::Diagnostics diag(c.source);
  const std::optional<exosim::EvalResult> e = exosim::evaluate(c, diag);
  if (e) {
    if (exosim::evalJson(*e).empty()) broken("empty eval JSON");
    for (const std::string& w : exosim::runWarnings(c, *e, 3e9, 1e8, 2e9))  // exosim run's warnings
      if (w.empty() || !validUtf8(w)) broken("an empty or non-UTF-8 warning");
  } else if (diag.empty()) {
    broken("evaluate failed, and nothing says why");
  }
  return 0;
}
