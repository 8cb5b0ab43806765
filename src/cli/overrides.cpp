#include "overrides.hpp"

#include <algorithm>
#include <optional>

#include "schema.hpp"

namespace exosim {

namespace {

/// The position of the '=' that ends the key path ('=' inside ["..."] is part of a key).
std::size_t overrideEquals(const std::string& arg) {
  bool quoted = false;
  for (std::size_t i = 0; i < arg.size(); ++i) {
    const char c = arg[i];
    if (quoted) {
      if (c == '\\') ++i;
      else if (c == '"') quoted = false;
    } else if (c == '"') {
      quoted = true;
    } else if (c == '=') {
      return i;
    }
  }
  return std::string::npos;
}

bool startsWith(const KeyPath& path, const KeyPath& prefix) {
  const auto& a = path.segments();
  const auto& b = prefix.segments();
  return a.size() >= b.size() && std::equal(b.begin(), b.end(), a.begin());
}

/// "the config has 3 links (indexes 0..2)" and the like, for an index past the end.
std::string itemsPhrase(const KeyPath& seq, std::size_t size) {
  const bool links = seq == KeyPath().key("links");
  const std::string what = links ? (size == 1 ? " link" : " links") : (size == 1 ? " item" : " items");
  std::string out = (links ? "the config has " : seq.str() + " has ");
  if (size == 0) return out + (links ? "no links" : "no items");
  return out + std::to_string(size) + what + " (indexes 0.." + std::to_string(size - 1) + ")";
}

/// Sets `path` of `root` to `value`. A missing map key is added (a null on the way becomes
/// a map); a sequence is never extended. False, with the failing path and a message, if
/// the path does not fit the tree.
bool setPath(YAML::Node root, const KeyPath& path, const YAML::Node& value, Override& o,
             KeyPath* where, std::string* error) {
  YAML::Node cur = root;
  KeyPath at;
  const auto& segs = path.segments();
  for (std::size_t k = 0; k < segs.size(); ++k) {
    const KeyPath::Segment& seg = segs[k];
    const bool last = k + 1 == segs.size();
    if (seg.is_index) {
      if (!cur.IsSequence()) {
        *where = at;
        *error = "expected a sequence (to set its item [" + std::to_string(seg.index) +
                 "]), found " + describe(cur);
        return false;
      }
      if (seg.index >= cur.size()) {
        *where = at.index(seg.index);
        *error = itemsPhrase(at, cur.size()) + "; --set changes items, it does not add them";
        return false;
      }
      YAML::Node next = cur[seg.index];
      at = at.index(seg.index);
      if (last) {
        next = value;  // Node assignment: replaces the item in the tree
        return true;
      }
      cur.reset(next);
      continue;
    }
    if (cur.IsNull() && !at.isRoot()) {
      cur = YAML::Node(YAML::NodeType::Map);  // replaces the null in the tree
      o.created.push_back(at);
    }
    if (!cur.IsMap()) {
      *where = at;
      *error = "expected a map (to set its key '" + seg.key + "'), found " + describe(cur);
      return false;
    }
    at = at.key(seg.key);
    YAML::Node found;
    bool has = false;
    for (auto it = cur.begin(); it != cur.end(); ++it) {
      const YAML::Node key = it->first;
      if (key.IsScalar() && key.Scalar() == seg.key) {
        found.reset(it->second);
        has = true;
        break;
      }
    }
    if (!has) {
      cur[seg.key] = last ? value : YAML::Node(YAML::NodeType::Map);
      o.created.push_back(at);
      if (last) return true;
      found.reset(cur[seg.key]);
    } else if (last) {
      for (auto it = cur.begin(); it != cur.end(); ++it)
        if (it->first.IsScalar() && it->first.Scalar() == seg.key) {
          o.replaced_key = markOf(it->first);
          break;
        }
      found = value;  // Node assignment: replaces the value in the tree
      return true;
    }
    cur.reset(found);
  }
  return true;
}

/// The --set (latest first) whose value holds `path`, or nullptr.
const Override* overrideOf(const std::vector<Override>& overrides, const KeyPath& path) {
  for (auto it = overrides.rbegin(); it != overrides.rend(); ++it) {
    if (startsWith(path, it->path)) return &*it;
    for (const KeyPath& c : it->created)
      if (startsWith(path, c)) return &*it;
  }
  return nullptr;
}

/// A mark of a node parsed from a --set value (a position in VALUE, or unknown for a key
/// the override added) as a position in the argument.
SourceMark relocated(const Override& o, SourceMark m) {
  if (!m.known()) return {1, 1, o.origin};
  if (o.replaced_key.known() && m.line == o.replaced_key.line && m.column == o.replaced_key.column)
    return {1, o.value_column + 1, o.origin};
  return {m.line, m.line == 1 ? m.column + o.value_column : m.column, o.origin};
}

}  // namespace

std::vector<Override> applyOverrides(YAML::Node doc, const std::vector<std::string>& args,
                                     Diagnostics& diag) {
  const bool apply = doc.IsMap();
  std::vector<Override> out;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& arg = args[i];
    const int origin = static_cast<int>(i) + 1;
    auto at = [&](int column) { return SourceMark{1, column, origin}; };
    const std::size_t eq = overrideEquals(arg);
    if (eq == std::string::npos) {
      diag.error(at(1), "", "expected KEY.PATH=VALUE such as links[0].mass=2.5, found '" + arg +
                                "' (no '=')");
      continue;
    }
    std::string why;
    const std::optional<KeyPath> path = KeyPath::parse(arg.substr(0, eq), &why);
    if (!path) {
      diag.error(at(1), "", "bad key path: " + why);
      continue;
    }
    if (path->isRoot()) {
      diag.error(at(1), "", "bad key path: --set changes a value below the root, such as links[0].mass");
      continue;
    }
    const std::string text = arg.substr(eq + 1);
    const int col0 = static_cast<int>(eq) + 1;
    YAML::Node value;
    try {
      bool stuck = false;
      const std::vector<YAML::Mark> starts = documentStarts(text, &stuck);
      if (stuck || starts.size() > 1) {
        diag.error(at(col0 + 1), *path,
                   "the value is not one YAML value (quote it: --set 'key=\"a, b\"')");
        continue;
      }
      value = YAML::Load(text);
    } catch (const YAML::Exception& e) {
      const SourceMark m = markOf(e.mark);
      diag.error(at(col0 + (m.line == 1 ? m.column : 1)), *path,
                 "the value is not valid YAML: " + e.msg);
      continue;
    }
    Override o;
    o.origin = origin;
    o.path = *path;
    o.value_column = col0;
    KeyPath where;
    if (!apply) continue;
    if (!setPath(doc, *path, value, o, &where, &why)) {
      diag.error(at(1), where, why);
      continue;
    }
    out.push_back(o);
  }
  return out;
}

void relocateOverrides(const std::vector<Override>& overrides, Diagnostics& diag, SourceMarks& marks) {
  if (overrides.empty()) return;
  // A path below an override's (or a key it created) is written starting with that path's
  // text: a key path without such a start is parsed no further (exosim sweep relocates every
  // mark of every run).
  std::vector<std::string> starts;
  for (const Override& o : overrides) {
    starts.push_back(o.path.str());
    for (const KeyPath& c : o.created) starts.push_back(c.str());
  }
  auto maybe = [&](const std::string& key) {
    for (const std::string& s : starts)
      if (key.compare(0, s.size(), s) == 0) return true;
    return false;
  };
  for (Diagnostic& d : diag.items()) {
    if (d.mark.origin > 0 || d.path.empty()) continue;
    const std::optional<KeyPath> p = KeyPath::parse(d.path);
    if (!p) continue;
    const Override* o = overrideOf(overrides, *p);
    if (!o) continue;
    if (d.file.empty())
      d.mark = relocated(*o, d.mark);
    else
      d.anchor = relocated(*o, d.anchor);  // a table file named by a --set value
  }
  for (auto& [key, mark] : marks.all()) {
    if (!maybe(key)) continue;
    const std::optional<KeyPath> p = KeyPath::parse(key);
    if (!p) continue;
    if (const Override* o = overrideOf(overrides, *p)) mark = relocated(*o, mark);
  }
  for (const Override& o : overrides)
    for (const KeyPath& c : o.created)
      if (!marks.contains(c)) marks.set(c, {1, 1, o.origin});
}

}  // namespace exosim
