// exosim — key paths into the config tree, as jq/yq write them (docs/config.md, "Key paths").
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

namespace exosim {

/// A location in the config tree: `links[1].initial.psi`. Map keys are joined by '.',
/// sequence indexes are 0-based in brackets, the root is written `.`. A key that is not
/// a plain identifier ([A-Za-z_][A-Za-z0-9_]*) is written `["like this"]`.
///
/// Used for every message (`file:line:col: links[1].mass: ...`), for the source marks of
/// a loaded config, and by `--set key.path=value`, hence parse().
class KeyPath {
 public:
  struct Segment {
    bool is_index = false;
    std::string key;        ///< when !is_index
    std::size_t index = 0;  ///< when is_index
    bool operator==(const Segment& o) const {
      return is_index == o.is_index && key == o.key && index == o.index;
    }
  };

  KeyPath() = default;  ///< the root

  KeyPath key(const std::string& k) const;
  KeyPath index(std::size_t i) const;
  KeyPath parent() const;  ///< the root's parent is the root

  bool isRoot() const { return segments_.empty(); }
  const std::vector<Segment>& segments() const { return segments_; }

  std::string str() const;

  /// Parses the written form (a leading '.' is accepted, as jq writes it). On failure
  /// returns nullopt and, if `error` is given, says why.
  static std::optional<KeyPath> parse(const std::string& text, std::string* error = nullptr);

  bool operator==(const KeyPath& o) const { return segments_ == o.segments_; }
  bool operator!=(const KeyPath& o) const { return !(*this == o); }

 private:
  std::vector<Segment> segments_;
};

}  // namespace exosim
