// exosim — `--set KEY.PATH=VALUE` overrides (docs/config.md, "Overrides (--set)"): parsed,
// applied to the YAML tree before it is read, and the messages about their values located
// in the argument (`<--set N>:1:COL`). Internal to exosim_core (uses yaml-cpp).
#pragma once

#include <yaml-cpp/yaml.h>

#include <string>
#include <vector>

#include "diagnostics.hpp"
#include "key_path.hpp"

namespace exosim {

/// One `--set KEY.PATH=VALUE`, once parsed and applied to the tree.
struct Override {
  int origin = 0;            ///< its 1-based position among the --set options
  KeyPath path;              ///< what it sets
  int value_column = 0;      ///< the 0-based offset of VALUE in the argument
  std::vector<KeyPath> created;  ///< the maps and keys it added to the tree
  /// The mark of the key in the file whose value it replaced (unknown if none): messages
  /// about a null value point at its key, which is then this one.
  SourceMark replaced_key;
};

/// Parses each --set and applies it to `doc` in order (if `doc` is a map; else only checks
/// them); reports malformed ones into `diag` (located in the argument: `<--set k>:1:COL`).
std::vector<Override> applyOverrides(YAML::Node doc, const std::vector<std::string>& args,
                                     Diagnostics& diag);

/// Points every message and mark about a value that came from a --set at that --set.
void relocateOverrides(const std::vector<Override>& overrides, Diagnostics& diag, SourceMarks& marks);

}  // namespace exosim
