// libFuzzer target: the study files of `exosim sweep` (src/cli/sweep_study.hpp) on arbitrary
// text: exosim::loadStudy (yaml-cpp, the study's key tables, every check), the formatting of
// every diagnostic, and, for a study that loads and has at most kMaxExpanded design points,
// what `exosim sweep --dry-run` and the start of a sweep do with it: the design expanded,
// the run ids, each point's `--set` overrides applied to a fixed base config (the loader's
// checks, no run), the results table's header and cells. No simulation runs here: the runs
// are sweep_run.cpp's (exosim_run, not in the fuzzing build). tools/ci/fuzz.sh runs it.
//
// Beyond the sanitizers' findings (crash, leak, undefined behaviour), a broken promise of
// the study reader aborts:
//   * a study that does not load has at least one diagnostic, each one line of UTF-8;
//   * a study that loads has a base config and parameters, each with a key path that
//     parses, a column name, and levels (a grid) or a distribution (random, lhs);
//   * its design points are numbered 0, 1, ... in order, one value per parameter, with
//     distinct ids of 16 hex digits that runId() gives again; a number's --set text reads
//     back as the same double; a grid has the product of its levels (no duplicate there);
//   * every point's overrides either load with the base config or say why;
//   * a table cell written with appendCsvCell() reads back through csvCells().
// A leading line `#shard K/N` (a YAML comment) is given to parseShard() and the points are
// sharded as `--shard` does: every point in exactly one of the N slices.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "fuzz_common.hpp"
#include "config.hpp"
#include "json.hpp"
#include "key_path.hpp"
#include "schema.hpp"
#include "sweep_study.hpp"

const char* const exofuzz::kFuzzerName = "fuzz_study";

namespace {
using exofuzz::broken;
using exofuzz::validUtf8;

/// The most design points expanded per input (expandDesign allows 10 million: too slow here).
constexpr double kMaxExpanded = 2000;
/// The points whose overrides are loaded with the base config, per input.
constexpr std::size_t kMaxLoaded = 4;

// The base config of every point: one link with the keys studies usually vary.
const char* const kBase = R"(links:
  - {name: thigh, mass: 7, inertia: 0.15, com_ratio: 0.43, rest_length: 0.45, stiffness: 1.0e4, damping: 5,
     force: {axial: {sine: {amplitude: 10, omega: 3}}}, initial: {psi: -1.0}}
simulation: {t_end: 1, dt_out: 0.01}
)";

void checkCsv(const std::vector<std::string>& cells) {
  std::string line;
  for (std::size_t k = 0; k < cells.size(); ++k) {
    if (k) line += ',';
    exosim::appendCsvCell(line, cells[k]);
  }
  if (exosim::csvCells(line, cells.size()) != cells) broken("a row's cells do not read back (appendCsvCell/csvCells)");
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  std::optional<exosim::Shard> shard;
  if (text.compare(0, 7, "#shard ") == 0) {
    const std::size_t end = text.find('\n');
    std::string error;
    shard = exosim::parseShard(text.substr(7, end == std::string::npos ? end : end - 7), &error);
    if (!shard && error.empty()) broken("a --shard refused without a message");
    if (shard && (shard->n < 1 || shard->k < 1 || shard->k > shard->n)) broken("a shard out of 1..N");
  }

  const exosim::StudyLoad r = exosim::loadStudy(text, "fuzz/study.yaml");
  for (const std::string& line : r.diagnostics.lines()) {
    if (line.empty()) broken("an empty diagnostic");
    if (!validUtf8(line)) broken("a diagnostic that is not UTF-8 (a key's bytes echoed raw)");
  }
  if (!r.study) {
    if (r.diagnostics.empty()) broken("the study did not load, and nothing says why");
    return 0;
  }
  if (!r.diagnostics.empty()) broken("a study loaded despite an error");
  const exosim::Study& s = *r.study;
  if (s.config.empty()) broken("a loaded study without a base config");
  if (s.parameters.empty()) broken("a loaded study without parameters");
  if (s.sets.size() != s.set_marks.size()) broken("set and set_marks differ in size");
  std::set<std::string> names;
  double points = s.design.type == exosim::DesignType::Grid ? 1.0 : static_cast<double>(s.design.samples);
  for (const exosim::StudyParameter& p : s.parameters) {
    if (!exosim::KeyPath::parse(p.path)) broken("a parameter's key path does not parse");
    if (p.name.empty() || !names.insert(p.name).second) broken("an empty or a repeated column name");
    if (p.kind != exosim::StudyParameter::Kind::Values && !(std::isfinite(p.a) && std::isfinite(p.b)))
      broken("a range or distribution with bounds that are not finite");
    if (s.design.type == exosim::DesignType::Grid) {
      if (p.levels.empty()) broken("a grid parameter without levels");
      points *= static_cast<double>(p.levels.size());
    }
    for (const exosim::StudyValue& v : p.levels) {
      if (p.numeric && !v.is_number) broken("a numeric parameter with a value that is not a number");
      double back = 0.0;
      if (v.is_number && (exosim::parseNumber(v.text, &back) != exosim::NumberParse::Ok || back != v.number))
        broken("a number's --set text does not read back as the number");
    }
  }
  if (s.design.type != exosim::DesignType::Grid && s.design.samples < 1) broken("a random or lhs design without samples");
  if (points > 1e7) broken("more than 10 million design points accepted");
  if (points > kMaxExpanded) return 0;  // keep each input fast

  long duplicates = -1;
  const std::vector<exosim::DesignPoint> pts = exosim::expandDesign(s, &duplicates);
  if (duplicates < 0 || static_cast<double>(pts.size()) + static_cast<double>(duplicates) != points)
    broken("points + duplicates != the design's size");
  if (s.design.type == exosim::DesignType::Grid && duplicates != 0) broken("a grid with a repeated point");
  std::set<std::string> ids;
  std::vector<long> in_shard(shard ? static_cast<std::size_t>(shard->n) : 0, 0);
  for (std::size_t k = 0; k < pts.size(); ++k) {
    const exosim::DesignPoint& p = pts[k];
    if (p.index != static_cast<long>(k)) broken("points not numbered 0, 1, ... in order");
    if (p.values.size() != s.parameters.size()) broken("a point without one value per parameter");
    if (p.id.size() != 16 || p.id.find_first_not_of("0123456789abcdef") != std::string::npos)
      broken("an id that is not 16 lowercase hex digits");
    if (!ids.insert(p.id).second) broken("two points with one id");
    if (exosim::runId(s, p.values) != p.id) broken("runId() does not give the point's id again");
    for (std::size_t j = 0; j < p.values.size(); ++j) {
      const exosim::StudyValue& v = p.values[j];
      double back = 0.0;
      if (v.is_number && (exosim::parseNumber(v.text, &back) != exosim::NumberParse::Ok || back != v.number))
        broken("a drawn number's --set text does not read back as the number");
      if (s.parameters[j].numeric && !(v.is_number && std::isfinite(v.number)))
        broken("a numeric parameter drew a value that is not a finite number");
    }
    if (shard) {
      int hits = 0;
      for (long kk = 1; kk <= shard->n && kk <= 64; ++kk) hits += exosim::Shard{kk, shard->n}.contains(p.id);
      if (shard->n <= 64 && hits != 1) broken("a point in no shard or in two");
    }
    const std::vector<std::string> ov = exosim::pointOverrides(s, p);
    if (ov.size() != s.sets.size() + s.parameters.size()) broken("a point's overrides: not set + one per parameter");
    if (k < kMaxLoaded) {
      exosim::LoadOptions options;
      options.overrides = ov;
      options.base_dir = "/nonexistent-fuzz-dir";
      const exosim::LoadResult loaded = exosim::loadConfig(kBase, "base.yaml", options);
      if (!loaded.ok() && loaded.diagnostics.empty()) broken("a point's overrides refused, and nothing says why");
      for (const std::string& line : loaded.diagnostics.lines())
        if (line.empty() || !validUtf8(line)) broken("an empty or non-UTF-8 diagnostic of a point's overrides");
    }
    // The table row's cells as `exosim sweep` writes them (sweep_run.cpp row()).
    std::vector<std::string> cells = {std::to_string(p.index), p.id};
    for (const exosim::StudyValue& v : p.values) cells.push_back(v.cell);
    cells.insert(cells.end(), {"completed", "a message, with \"quotes\"", "0.5"});
    checkCsv(cells);
  }
  const std::string header = exosim::tableHeader(s, s.metrics);
  if (header.find('\n') != std::string::npos) broken("a table header with a line break");
  bool plain = true;  // metric names are checked against the runs' columns later (sweep_run.cpp)
  for (const std::string& m : s.metrics) plain = plain && m.find_first_of(",\"\n\r") == std::string::npos;
  if (plain && exosim::csvCells(header, 1000).size() != 5 + s.parameters.size() + s.metrics.size())
    broken("a table header without one column per parameter and metric");
  return 0;
}
