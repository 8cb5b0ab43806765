// exosim — YAML merge keys and shared values (docs/config.md, "Sharing values: anchors and
// merge keys"): `<<: *name` and `<<: [*a, *b]` resolved on the parsed tree before the
// loader reads it, and, for --set, every aliased value copied to where it is used.
// Internal to exosim_core (uses yaml-cpp).
#pragma once

#include <yaml-cpp/yaml.h>

#include <cstddef>
#include <unordered_set>

#include "diagnostics.hpp"

namespace exosim {

/// The most keys that merge keys may add in all (a file of chained merges could otherwise
/// grow quadratically, a "billion laughs" of merges).
constexpr std::size_t kMaxMergedKeys = 1000000;
/// The most values that unshareAliases() may copy (aliases expand exponentially).
constexpr std::size_t kMaxAliasCopies = 250000;
/// The deepest nesting that either walk follows (through aliases, a chain of them).
constexpr std::size_t kMaxAliasDepth = 1000;

/// Resolves the merge keys of every map of `doc` in place, with YAML 1.1's semantics
/// (yaml.org/type/merge.html): a plain (unquoted) key `<<` whose value is a map, or a
/// sequence of maps, adds their keys to the map; a key written in the map wins over a
/// merged one, and an earlier map of the sequence wins over a later one. The merged key
/// and value are those of the merged map (so their marks are where they are written, in
/// the anchor's definition); a key repeated within one merged map stays repeated (the
/// loader reports the duplicate). Reports, located at the `<<` key: a value that is not a
/// map or a sequence of maps, a map that merges itself (or a map holding it), a second
/// `<<` in a map, and more than kMaxMergedKeys merged keys. Returns false if it reported.
bool resolveMergeKeys(YAML::Node doc, Diagnostics& diag);

/// Makes `doc` a tree: a value reached through a second alias (or merged into a second
/// map) is replaced there by a copy, with the same marks, so that a --set of one place
/// changes only that place. The top-level `definitions` is left as it is (it is not read).
/// Reports more than kMaxAliasCopies copies or a nesting deeper than kMaxAliasDepth, and
/// returns false then (`doc` is left as it was). A cycle (an alias inside its own anchor)
/// is left shared.
bool unshareAliases(YAML::Node& doc, Diagnostics& diag);

/// A copy of `doc` that shares no node with it, each node with its type, text, tag, style
/// and mark (yaml-cpp's Clone drops the marks); a node that `doc` reaches twice (a cycle)
/// is copied once and reached twice in the copy too. Only reads `doc`: copies of one
/// document may be made on several threads at once (ParsedConfig, config.hpp).
YAML::Node deepCopy(const YAML::Node& doc);

/// The nodes that `doc` reaches more than once (an alias left shared, a cycle): the only
/// ones that deepCopy() has to look up. Made once for a tree copied many times.
struct SharedNodes {
  std::unordered_set<const void*> ids;
};
SharedNodes sharedNodes(const YAML::Node& doc);

/// deepCopy(doc) with `shared` = sharedNodes(doc) (of this very tree, unchanged since): the
/// same copy, without a lookup table of every node (exosim sweep copies the tree per run).
YAML::Node deepCopy(const YAML::Node& doc, const SharedNodes& shared);

}  // namespace exosim
