#include "yaml_merge.hpp"

#include <string>
#include <unordered_map>
#include <unordered_set>
#include <vector>

#include "key_path.hpp"
#include "schema.hpp"

namespace exosim {
struct YamlNodeAccess;
}  // namespace exosim

namespace YAML {
/// yaml-cpp's public API has neither a node's identity (which an alias shares with its
/// anchor) nor a way to give a new node a mark; yaml-cpp befriends every as_if<T, S>, and
/// this specialization is exosim's one use of that (yaml-cpp 0.7 and 0.8 alike).
template <>
struct as_if<exosim::YamlNodeAccess, exosim::YamlNodeAccess> {
  static const void* id(const Node& n) {
    n.EnsureNodeExists();
    return n.m_pNode;
  }
  /// A new node like `n` (type, text, tag, style, mark) but without children, made in the
  /// memory of `n`'s document: putting it in that document then merges no memory (which
  /// copies a set of every node: quadratic over many copies).
  static Node likeOf(const Node& n) { return likeOf(n, n); }
  /// The same, made in the memory of `owner`'s document.
  static Node likeOf(const Node& n, const Node& owner) {
    n.EnsureNodeExists();
    owner.EnsureNodeExists();
    const detail::node& from = *n.m_pNode;
    detail::node& out = owner.m_pMemory->create_node();
    if (from.type() == NodeType::Scalar)
      out.set_scalar(from.scalar());
    else
      out.set_type(from.type());
    out.set_tag(from.tag());
    out.set_style(from.style());
    out.set_mark(from.mark());
    return Node(out, owner.m_pMemory);
  }
};
}  // namespace YAML

namespace exosim {

namespace {

using Access = YAML::as_if<YamlNodeAccess, YamlNodeAccess>;

/// A plain `<<` (or one tagged !!merge); a quoted "<<" is an ordinary key.
bool isMergeKey(const YAML::Node& key) {
  return key.IsScalar() && key.Scalar() == "<<" &&
         (key.Tag() == "?" || key.Tag() == "tag:yaml.org,2002:merge");
}

KeyPath keyPath(const KeyPath& map, const YAML::Node& key) {
  return key.IsScalar() ? map.key(key.Scalar()) : map;
}

std::string depthMessage() {
  return "the config nests deeper than " + std::to_string(kMaxAliasDepth) +
         " levels (through its aliases)";
}

/// The merge walk: every map and sequence once (aliases share nodes), post-order, so that
/// a merged map is complete (its own merges done) when it is merged: an anchor comes
/// before its aliases, so it is either done or an ancestor of the `<<` (a cycle).
class Merger {
 public:
  explicit Merger(Diagnostics& diag) : diag_(diag) {}

  void visit(const YAML::Node& node, const KeyPath& path, std::size_t depth) {
    if (!node.IsMap() && !node.IsSequence()) return;
    const void* id = Access::id(node);
    if (!state_.emplace(id, State::InProgress).second) return;  // done, or an ancestor
    if (depth > kMaxAliasDepth) {
      if (!deep_) diag_.error(markOf(node), path, depthMessage());
      deep_ = true;
    } else if (node.IsSequence()) {
      std::size_t i = 0;
      for (const YAML::Node& item : node) visit(item, path.index(i++), depth + 1);
    } else {
      std::vector<YAML::Node> merge_keys, merge_values;
      for (auto it = node.begin(); it != node.end(); ++it) {
        const YAML::Node k = it->first;
        const YAML::Node v = it->second;
        if (isMergeKey(k)) {
          merge_keys.push_back(k);
          merge_values.push_back(v);
        }
        visit(v, keyPath(path, k), depth + 1);
      }
      if (!merge_keys.empty()) merge(node, path, merge_keys, merge_values);
    }
    state_[id] = State::Done;
  }

  bool ok() const { return ok_; }

 private:
  enum class State { InProgress, Done };

  void error(const YAML::Node& at, const KeyPath& path, const std::string& message) {
    diag_.error(markOf(at), path, message);
    ok_ = false;
  }

  /// The maps that the value of a `<<` names, reporting what is not one.
  std::vector<YAML::Node> sources(const YAML::Node& key, const YAML::Node& value,
                                  const KeyPath& path) {
    const std::string expected = "expected a map to merge (<<: *name) or a sequence of maps "
                                 "(<<: [*a, *b]), found ";
    std::vector<YAML::Node> out;
    if (value.IsMap()) {
      out.push_back(value);
    } else if (value.IsSequence()) {
      std::size_t i = 0;
      for (const YAML::Node& item : value) {
        if (item.IsMap())
          out.push_back(item);
        else
          error(key, path.index(i), "expected a map to merge (an alias such as *name), found " +
                                        describe(item));
        ++i;
      }
    } else {
      error(key, path, expected + describe(value));
    }
    for (auto it = out.begin(); it != out.end();) {
      const auto s = state_.find(Access::id(*it));
      if (s != state_.end() && s->second == State::InProgress) {
        error(key, path, "a map cannot merge itself or a map that holds it");
        it = out.erase(it);
      } else {
        ++it;
      }
    }
    return out;
  }

  void merge(YAML::Node map, const KeyPath& path, const std::vector<YAML::Node>& merge_keys,
             const std::vector<YAML::Node>& merge_values) {
    const KeyPath at = path.key("<<");
    for (std::size_t i = 1; i < merge_keys.size(); ++i) {
      const SourceMark first = markOf(merge_keys[0]);
      error(merge_keys[i], at,
            "duplicate key '<<' (first at line " + std::to_string(first.line) + ", column " +
                std::to_string(first.column) + "); merge several maps with <<: [*a, *b]");
    }
    const std::vector<YAML::Node> from = sources(merge_keys[0], merge_values[0], at);
    for (const YAML::Node& k : merge_keys) map.remove(k);
    std::unordered_set<std::string> names;  // the keys present: the map's own, then merged
    for (auto it = map.begin(); it != map.end(); ++it)
      if (it->first.IsScalar()) names.insert(it->first.Scalar());
    std::vector<std::pair<YAML::Node, YAML::Node>> added;
    for (const YAML::Node& source : from) {
      std::vector<std::string> these;
      for (auto it = source.begin(); it != source.end(); ++it) {
        const YAML::Node k = it->first;
        if (k.IsScalar()) {
          if (names.count(k.Scalar())) continue;
          these.push_back(k.Scalar());
        }
        added.emplace_back(k, it->second);
      }
      names.insert(these.begin(), these.end());  // a key repeated in one source stays repeated
    }
    merged_ += added.size();
    if (merged_ > kMaxMergedKeys) {
      if (!too_many_)
        error(merge_keys[0], at,
              "the merge keys add more than " + std::to_string(kMaxMergedKeys) +
                  " keys in all (a limit against documents that grow by merging)");
      too_many_ = true;
      return;
    }
    for (const auto& [k, v] : added) map.force_insert(k, v);
  }

  Diagnostics& diag_;
  std::unordered_map<const void*, State> state_;
  std::size_t merged_ = 0;
  bool ok_ = true;
  bool deep_ = false;
  bool too_many_ = false;
};

/// The unsharing walk: a node met a second time is copied, and so is every map and
/// sequence above a copy (a node is never changed in place: it may be shared).
class Unsharer {
 public:
  explicit Unsharer(Diagnostics& diag) : diag_(diag) {}

  YAML::Node place(const YAML::Node& node, const KeyPath& path, std::size_t depth) {
    if (failed_ || !node.IsDefined()) return node;
    const void* id = Access::id(node);
    if (stack_.count(id)) return node;  // a cycle: left shared
    const bool again = !seen_.insert(id).second;
    if (again && ++copies_ > kMaxAliasCopies)
      return fail(node, path,
                  "with --set each aliased value is copied to where it is used, and the "
                  "aliases expand to more than " + std::to_string(kMaxAliasCopies) +
                      " values (a limit against exponentially growing documents)");
    if (depth > kMaxAliasDepth) return fail(node, path, depthMessage());
    if (!node.IsMap() && !node.IsSequence()) return again ? copy(node, {}, {}) : node;
    stack_.insert(id);
    std::vector<YAML::Node> keys, values;
    bool changed = again;
    std::size_t i = 0;
    for (auto it = node.begin(); it != node.end(); ++it, ++i) {
      const bool is_map = node.IsMap();
      const YAML::Node k = is_map ? YAML::Node(it->first) : YAML::Node();
      const YAML::Node v = is_map ? YAML::Node(it->second) : YAML::Node(*it);
      const bool definitions = depth == 0 && is_map && k.IsScalar() && k.Scalar() == "definitions";
      const YAML::Node p = definitions ? v : place(v, is_map ? keyPath(path, k) : path.index(i), depth + 1);
      changed = changed || !p.is(v);
      keys.push_back(k);
      values.push_back(p);
    }
    stack_.erase(id);
    return changed && !failed_ ? copy(node, keys, values) : node;
  }

  bool failed() const { return failed_; }

 private:
  YAML::Node fail(const YAML::Node& node, const KeyPath& path, const std::string& message) {
    diag_.error(markOf(node), path, message);
    failed_ = true;
    return node;
  }

  /// A new node like `node` (type, text, tag, style, mark) with these children.
  static YAML::Node copy(const YAML::Node& node, const std::vector<YAML::Node>& keys,
                         const std::vector<YAML::Node>& values) {
    YAML::Node out = Access::likeOf(node);
    if (node.IsMap())
      for (std::size_t i = 0; i < keys.size(); ++i) out.force_insert(keys[i], values[i]);
    else if (node.IsSequence())
      for (const YAML::Node& v : values) out.push_back(v);
    return out;
  }

  Diagnostics& diag_;
  std::unordered_set<const void*> seen_, stack_;
  std::size_t copies_ = 0;
  bool failed_ = false;
};

/// The deep copy of deepCopy(): every node copied once into the memory of `owner_`. With
/// `shared` (sharedNodes() of the tree), only the nodes it lists are looked up and kept
/// (every other node is reached once): the same copy without a table entry per node.
class Copier {
 public:
  explicit Copier(const SharedNodes* shared = nullptr) : shared_(shared) {}
  YAML::Node copy(const YAML::Node& node) {
    if (!node.IsDefined()) return node;
    const void* id = Access::id(node);
    const bool memo = !shared_ || shared_->ids.count(id) != 0;
    if (memo) {
      const auto done = copies_.find(id);
      if (done != copies_.end()) return done->second;  // shared (or a cycle): stays so
    }
    YAML::Node out = Access::likeOf(node, owner_);
    if (memo) copies_.emplace(id, out);
    if (node.IsMap())
      for (auto it = node.begin(); it != node.end(); ++it) out.force_insert(copy(it->first), copy(it->second));
    else if (node.IsSequence())
      for (auto it = node.begin(); it != node.end(); ++it) out.push_back(copy(*it));
    return out;
  }

 private:
  const SharedNodes* shared_;
  YAML::Node owner_{YAML::NodeType::Null};  ///< a new document's memory
  std::unordered_map<const void*, YAML::Node> copies_;
};

/// sharedNodes()' walk, in the order of Copier::copy: a node seen again is shared.
void findShared(const YAML::Node& node, std::unordered_set<const void*>& seen, SharedNodes& out) {
  if (!node.IsDefined()) return;
  const void* id = Access::id(node);
  if (!seen.insert(id).second) {
    out.ids.insert(id);
    return;
  }
  if (node.IsMap())
    for (auto it = node.begin(); it != node.end(); ++it) {
      findShared(it->first, seen, out);
      findShared(it->second, seen, out);
    }
  else if (node.IsSequence())
    for (auto it = node.begin(); it != node.end(); ++it) findShared(*it, seen, out);
}

}  // namespace

YAML::Node deepCopy(const YAML::Node& doc) {
  Copier c;
  return c.copy(doc);
}

SharedNodes sharedNodes(const YAML::Node& doc) {
  SharedNodes out;
  std::unordered_set<const void*> seen;
  findShared(doc, seen, out);
  return out;
}

YAML::Node deepCopy(const YAML::Node& doc, const SharedNodes& shared) {
  Copier c(&shared);
  return c.copy(doc);
}

bool resolveMergeKeys(YAML::Node doc, Diagnostics& diag) {
  Merger m(diag);
  m.visit(doc, KeyPath(), 0);
  return m.ok();
}

bool unshareAliases(YAML::Node& doc, Diagnostics& diag) {
  Unsharer u(diag);
  const YAML::Node tree = u.place(doc, KeyPath(), 0);
  if (u.failed()) return false;
  doc.reset(tree);
  return true;
}

}  // namespace exosim
