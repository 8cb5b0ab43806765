// libFuzzer target: the motion files of `exosim inverse` (src/cli/motion_file.hpp), then,
// for a motion that parses, its preparation against a fixed two-link leg (joint angles or
// absolute angles, lengths, differentiation, the filter when the first byte says so) and the
// inverse dynamics of every sample (src/cli/inverse_core.hpp). First the same text is read
// as `exosim animate` reads a run output (the same parser, one sample enough, the form
// checked against the name's extension: bits 5-6 of the first byte pick csv, jsonl or sto;
// src/cli/animate_read.cpp) and, when it reads, checked against the leg and laid out as the
// viewer's data (buildViewerData, src/cli/animate_html.cpp; bit 7: at most 3 samples kept).
// The three formats of both readers: exosim's CSV, JSON Lines and OpenSim Storage (.sto/.mot).
// tools/ci/fuzz.sh runs it.
//
// Beyond the sanitizers' findings, a broken promise aborts:
//   * a motion that parses has at least 2 samples, strictly increasing finite times, finite
//     values, one name per column and increasing line numbers;
//   * a motion that fails to parse or to prepare has at least one message;
//   * a run output that animate refuses has at least one message; one that it takes has
//     viewer data (JSON) with at most the run's samples, the first and the last kept.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "fuzz_common.hpp"
#include "animate.hpp"
#include "config.hpp"
#include "inverse_core.hpp"
#include "motion_file.hpp"

const char* const exofuzz::kFuzzerName = "fuzz_motion";

namespace {
using exofuzz::broken;

const char* const kLeg = R"(angles: deg
chart: {pole: -y, azimuth_zero: -z}
links:
  - {name: thigh, mass: 7, inertia: 0.15, com_ratio: 0.43, rest_length: 0.45, stiffness: 1000,
     joint: {type: hip_right, motor: [0, null]}}
  - {name: shank, mass: 4, inertia: 0.14, com_ratio: 0.43, rest_length: 0.42,
     length: {mode: prescribed, delta: {sine: {amplitude: 0.01, omega: 5}}}, joint: {type: knee, motor: 0}}
external_forces:
  - {link: shank, force: [0, 0, 100]}
)";

const exosim::Config& leg() {
  static const exosim::Config cfg = [] {
    exosim::LoadResult r = exosim::loadConfig(kLeg, "leg.yaml");
    if (!r.ok()) broken("the fuzzer's own config does not load");
    return *r.config;
  }();
  return cfg;
}
/// exosim animate's reading of a run output (animate_command.cpp), then the viewer's data.
void animateRead(std::uint8_t mode, const std::string& text) {
  const int f = (mode >> 5) & 3;
  const exosim::OutputFormat format = f == 1 ? exosim::OutputFormat::JsonLines : f == 2 ? exosim::OutputFormat::Sto : exosim::OutputFormat::Csv;
  exosim::RunTable table;
  std::vector<std::string> errors;
  if (!exosim::readRunTable(text, "run.out", format, &table, &errors)) {
    if (errors.empty()) broken("a run output that animate does not read has no message");
    return;
  }
  if (table.rows() < 1 || table.columns.empty() || table.columns[0] != "t" ||
      table.values.size() != table.rows() * table.columns.size() || table.column_pos.size() != table.columns.size())
    broken("a run table's shapes");
  if (table.rows() > 4000 || table.columns.size() > 64) return;  // keep each input fast
  exosim::ViewerOptions options;
  if (mode & 128) options.max_samples = 3;
  exosim::ViewerData data;
  errors.clear();
  if (!exosim::buildViewerData(leg(), table, options, &data, &errors)) {
    if (errors.empty()) broken("a run output that the viewer refuses has no message");
    return;
  }
  if (data.json.empty() || data.samples != table.rows() || data.kept < 1 || data.kept > data.samples || data.stride < 1)
    broken("the viewer's data");
}
}  // namespace

// The fuzzer links animate_html.cpp without the generated page (viewer_template.cpp): the
// page's text is not fuzzed, only the data that goes into it.
const char* exosim::viewerTemplate() { return "<script>@EXODYN_DATA@</script>"; }

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const std::uint8_t mode = data[0];
  const std::string text(reinterpret_cast<const char*>(data + 1), size - 1);
  animateRead(mode, text);
  exosim::MotionTable table;
  exosim::Diagnostics diag("motion.csv");
  if (!exosim::parseMotion(text, &table, &diag)) {
    if (diag.empty()) broken("a motion that does not parse has no message");
    return 0;
  }
  const std::size_t n = table.t.size();
  if (n < 2) broken("fewer than 2 samples");
  if (static_cast<std::size_t>(table.values.rows()) != n || static_cast<std::size_t>(table.values.cols()) != table.columns.size() ||
      table.line.size() != n)
    broken("shapes");
  for (std::size_t k = 0; k < n; ++k) {
    if (!std::isfinite(table.t[k]) || (k > 0 && !(table.t[k] > table.t[k - 1]))) broken("times");
    if (k > 0 && !(table.line[k] > table.line[k - 1])) broken("line numbers");
  }
  if (!table.values.allFinite()) broken("a value is not finite");
  if (n > 4000 || table.columns.size() > 64) return 0;  // keep each input fast
  exosim::InverseSettings settings;
  if (mode & 1) settings.filter_hz = 1.0 + (mode >> 4);
  if (mode & 2) settings.stencil = 3;
  if (mode & 4) settings.coordinates = "joint";
  if (mode & 8) settings.angles = "deg";
  exosim::PreparedMotion motion;
  exosim::Diagnostics diag2("motion.csv");
  if (!exosim::prepareMotion(leg(), table, settings, &motion, &diag2)) {
    if (diag2.empty()) broken("a motion that does not prepare has no message");
    return 0;
  }
  (void)exosim::inverseDynamicsOf(leg(), motion);
  return 0;
}
