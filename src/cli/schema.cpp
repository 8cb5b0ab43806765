#include "schema.hpp"

#include <yaml-cpp/eventhandler.h>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <stdexcept>
#include <limits>
#include <sstream>
#include <system_error>


namespace exosim {

SourceMark markOf(const YAML::Mark& m) {
  if (m.line < 0 || m.column < 0) return {};
  return {m.line + 1, m.column + 1};
}

SourceMark markOf(const YAML::Node& node) {
  if (!node.IsDefined()) return {};
  return markOf(node.Mark());
}

namespace {

/// Records where each YAML document starts, building nothing.
class DocumentStarts : public YAML::EventHandler {
 public:
  std::vector<YAML::Mark> starts;
  void OnDocumentStart(const YAML::Mark& mark) override { starts.push_back(mark); }
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark&, YAML::anchor_t) override {}
  void OnAlias(const YAML::Mark&, YAML::anchor_t) override {}
  void OnScalar(const YAML::Mark&, const std::string&, YAML::anchor_t, const std::string&) override {}
  void OnSequenceStart(const YAML::Mark&, const std::string&, YAML::anchor_t,
                       YAML::EmitterStyle::value) override {}
  void OnSequenceEnd() override {}
  void OnMapStart(const YAML::Mark&, const std::string&, YAML::anchor_t,
                  YAML::EmitterStyle::value) override {}
  void OnMapEnd() override {}
};

const char* const kStrTag = "tag:yaml.org,2002:str";

std::string clip(const std::string& s) {
  std::string out;
  for (char c : s) {
    if (out.size() >= 40) return out + "...";
    out += (c == '\n' || c == '\r' || c == '\t') ? ' ' : c;
  }
  return out;
}

bool isBoolText(const std::string& t) {
  return t == "true" || t == "True" || t == "TRUE" || t == "false" || t == "False" ||
         t == "FALSE";
}

std::size_t digits(const std::string& t, std::size_t& i) {
  const std::size_t start = i;
  while (i < t.size() && std::isdigit(static_cast<unsigned char>(t[i]))) ++i;
  return i - start;
}

}  // namespace

bool isPlainScalar(const YAML::Node& node) {
  if (!node.IsScalar()) return false;
  const std::string& tag = node.Tag();
  return tag == "?" || tag == "tag:yaml.org,2002:float" || tag == "tag:yaml.org,2002:int";
}

NumberParse parseNumber(const std::string& text, double* value) {
  const std::string& t = text;
  if (t == ".inf" || t == ".Inf" || t == ".INF" || t == "+.inf" || t == "+.Inf" || t == "+.INF") {
    *value = std::numeric_limits<double>::infinity();
    return NumberParse::Ok;
  }
  if (t == "-.inf" || t == "-.Inf" || t == "-.INF") {
    *value = -std::numeric_limits<double>::infinity();
    return NumberParse::Ok;
  }
  if (t == ".nan" || t == ".NaN" || t == ".NAN") {
    *value = std::numeric_limits<double>::quiet_NaN();
    return NumberParse::Ok;
  }
  // [-+]? ( digits ( '.' digits* )? | '.' digits ) ( [eE] [-+]? digits )?
  std::size_t i = 0;
  if (i < t.size() && (t[i] == '+' || t[i] == '-')) ++i;
  const std::size_t int_digits = digits(t, i);
  std::size_t frac_digits = 0;
  if (i < t.size() && t[i] == '.') {
    ++i;
    frac_digits = digits(t, i);
  }
  if (int_digits == 0 && frac_digits == 0) return NumberParse::NotANumber;
  if (i < t.size() && (t[i] == 'e' || t[i] == 'E')) {
    ++i;
    if (i < t.size() && (t[i] == '+' || t[i] == '-')) ++i;
    if (digits(t, i) == 0) return NumberParse::NotANumber;
  }
  if (i != t.size()) return NumberParse::NotANumber;
  const char* first = t.data() + (t[0] == '+' ? 1 : 0);
  const char* last = t.data() + t.size();
  double v = 0;
  const auto r = std::from_chars(first, last, v);
  if (r.ec == std::errc::result_out_of_range) return NumberParse::OutOfRange;
  if (r.ec != std::errc() || r.ptr != last) return NumberParse::NotANumber;
  *value = v;
  return NumberParse::Ok;
}

std::string describe(const YAML::Node& node) {
  if (!node.IsDefined() || node.IsNull()) return "nothing (null)";
  if (node.IsMap()) return node.size() == 0 ? "an empty map" : "a map";
  if (node.IsSequence()) {
    const std::size_t n = node.size();
    if (n == 0) return "an empty sequence";
    return "a sequence of " + std::to_string(n) + (n == 1 ? " item" : " items");
  }
  const std::string& t = node.Scalar();
  const std::string& tag = node.Tag();
  double v = 0;
  if (tag == "!" || tag == kStrTag) {
    std::string d = "the string \"" + clip(t) + "\"";
    if (parseNumber(t, &v) == NumberParse::Ok) d += " (quoted: remove the quotes for a number)";
    return d;
  }
  if (isPlainScalar(node)) {
    if (isBoolText(t)) return "the boolean " + t;
    if (parseNumber(t, &v) != NumberParse::NotANumber) return "the number " + t;
    return "the string '" + clip(t) + "'";
  }
  return "the value '" + clip(t) + "' tagged " + tag;
}

MapReader::MapReader(ReadContext& ctx, const YAML::Node& node, const KeyPath& path,
                     const KeyTable& table, const std::string& what, SourceMark null_mark)
    : table_(table), path_(path) {
  const bool null = !node.IsDefined() || node.IsNull();
  mark_ = null ? null_mark : markOf(node);
  if (!node.IsMap()) {
    ctx.diag.error(mark_, path, "expected " + what + ", found " + describe(node));
    return;
  }
  ok_ = true;
  ctx.marks.set(path, mark_);
  std::vector<std::string> names;  // the known keys, for a message about an unknown one
  std::map<std::string, SourceMark> seen;  // every key, known or not
  std::vector<std::string> suggested;      // known keys offered by "did you mean"
  for (auto it = node.begin(); it != node.end(); ++it) {
    // Copies: yaml-cpp's iterator yields a temporary pair, references to it dangle.
    const YAML::Node k = it->first;
    const YAML::Node v = it->second;
    if (!k.IsScalar()) {
      ctx.diag.error(markOf(k), path, "a key must be a name, found " + describe(k) + " as a key");
      continue;
    }
    const std::string name = k.Scalar();
    const KeyPath kp = path.key(name);
    auto s = seen.find(name);
    if (s != seen.end()) {
      ctx.diag.error(markOf(k), kp,
                     "duplicate key '" + name + "' (first at line " +
                         std::to_string(s->second.line) + ", column " +
                         std::to_string(s->second.column) + ")");
      continue;
    }
    seen[name] = markOf(k);
    bool known = false;
    for (const KeySpec& spec : table) known = known || name == spec.name;
    if (known) {
      entries_[name] = {k, v};
      ctx.marks.set(kp, valueMark(name));
      continue;
    }
    if (names.empty())
      for (const KeySpec& spec : table) names.emplace_back(spec.name);
    std::string msg = "unknown key '" + name + "'";
    const std::string guess = didYouMean(name, names);
    if (!guess.empty()) {
      msg += "; did you mean '" + guess + "'?";
      suggested.push_back(guess);
    } else {
      msg += " (known keys here:";
      for (std::size_t i = 0; i < names.size(); ++i) msg += (i ? ", " : " ") + names[i];
      msg += ")";
    }
    ctx.diag.error(markOf(k), kp, msg);
  }
  // A required key that a misspelt one was taken for is not reported again as missing.
  for (const KeySpec& s : table)
    if (s.need == Need::Required && !has(s.name) &&
        std::find(suggested.begin(), suggested.end(), s.name) == suggested.end()) {
      std::string msg = std::string("missing required key '") + s.name + "' (" + s.help;
      if (*s.unit) msg += std::string(" ") + s.unit;
      ctx.diag.error(mark_, path.key(s.name), msg + ")");
    }
}

SourceMark MapReader::valueMark(const std::string& key) const {
  const Entry& e = entries_.at(key);
  if (!e.value.IsDefined() || e.value.IsNull()) return markOf(e.key);
  return markOf(e.value);
}

const KeySpec& MapReader::spec(const std::string& key) const {
  for (const KeySpec& s : table_)
    if (key == s.name) return s;
  throw std::logic_error("MapReader::spec: '" + key + "' is not in the table");
}

std::optional<double> readNumber(ReadContext& ctx, const YAML::Node& node, const KeyPath& path,
                                 SourceMark mark, const char* unit) {
  if (isPlainScalar(node)) {
    double v = 0;
    switch (parseNumber(node.Scalar(), &v)) {
      case NumberParse::Ok: return v;
      case NumberParse::OutOfRange:
        ctx.diag.error(mark, path,
                       "the number " + node.Scalar() + " is outside the range of a double");
        return std::nullopt;
      case NumberParse::NotANumber: break;
    }
  }
  std::string msg = "expected a number";
  if (unit && *unit) msg += std::string(" ") + unit;
  ctx.diag.error(mark, path, msg + ", found " + describe(node));
  return std::nullopt;
}

std::optional<double> readNumber(ReadContext& ctx, const MapReader& map, const std::string& key) {
  return readNumber(ctx, map.value(key), map.path(key), map.valueMark(key), map.spec(key).unit);
}

std::vector<YAML::Mark> documentStarts(const std::string& text, bool* stuck) {
  std::istringstream in(text);
  YAML::Parser parser(in);
  DocumentStarts d;
  *stuck = false;
  while (d.starts.size() < 2 && parser.HandleNextDocument(d)) {
    if (d.starts.size() == 2 && d.starts[1].pos == d.starts[0].pos) {
      *stuck = true;
      d.starts.pop_back();
      break;
    }
  }
  return d.starts;
}

std::optional<double> readFiniteNumber(ReadContext& ctx, const YAML::Node& node, const KeyPath& path,
                                       SourceMark mark, const char* unit) {
  const auto v = readNumber(ctx, node, path, mark, unit);
  if (!v) return std::nullopt;
  if (!std::isfinite(*v)) {
    ctx.diag.error(mark, path, "must be a finite number, found " + node.Scalar());
    return std::nullopt;
  }
  return v;
}

std::optional<double> readFiniteNumber(ReadContext& ctx, const MapReader& map, const std::string& key,
                                       const char* unit) {
  return readFiniteNumber(ctx, map.value(key), map.path(key), map.valueMark(key), unit);
}

std::optional<long> readInteger(ReadContext& ctx, const YAML::Node& node, const KeyPath& path,
                                SourceMark mark) {
  if (isPlainScalar(node)) {
    const std::string& t = node.Scalar();
    std::size_t i = (!t.empty() && (t[0] == '-' || t[0] == '+')) ? 1 : 0;
    const std::size_t start = i;
    if (digits(t, i) > 0 && i == t.size()) {
      long v = 0;
      const auto r = std::from_chars(t.data() + start, t.data() + t.size(), v);
      if (r.ec == std::errc()) return t[0] == '-' ? -v : v;
    }
  }
  ctx.diag.error(mark, path, "expected an integer, found " + describe(node));
  return std::nullopt;
}

std::optional<bool> readBool(ReadContext& ctx, const YAML::Node& node, const KeyPath& path,
                             SourceMark mark) {
  if (isPlainScalar(node) && isBoolText(node.Scalar())) return node.Scalar()[0] != 'f' && node.Scalar()[0] != 'F';
  ctx.diag.error(mark, path, "expected true or false, found " + describe(node));
  return std::nullopt;
}

std::optional<std::string> readChoice(ReadContext& ctx, const YAML::Node& node,
                                      const KeyPath& path, SourceMark mark,
                                      const std::vector<std::string>& choices) {
  std::string list;
  for (std::size_t i = 0; i < choices.size(); ++i)
    list += (i == 0 ? "" : i + 1 == choices.size() ? " or " : ", ") + choices[i];
  if (node.IsScalar()) {
    const std::string& t = node.Scalar();
    for (const std::string& c : choices)
      if (t == c) return t;
    std::string msg = "expected " + list + ", found " + describe(node);
    const std::string guess = didYouMean(t, choices);
    if (!guess.empty()) msg += "; did you mean '" + guess + "'?";
    ctx.diag.error(mark, path, msg);
    return std::nullopt;
  }
  ctx.diag.error(mark, path, "expected " + list + ", found " + describe(node));
  return std::nullopt;
}

std::optional<std::string> readText(ReadContext& ctx, const YAML::Node& node,
                                    const KeyPath& path, SourceMark mark, const char* expected) {
  if (node.IsScalar()) return node.Scalar();
  ctx.diag.error(mark, path, std::string("expected ") + expected + ", found " + describe(node));
  return std::nullopt;
}

}  // namespace exosim
