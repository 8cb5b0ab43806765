#include "key_path.hpp"

#include <cctype>

namespace exosim {
namespace {

bool isIdentifier(const std::string& s) {
  if (s.empty()) return false;
  const auto first = static_cast<unsigned char>(s[0]);
  if (!(std::isalpha(first) || first == '_')) return false;
  for (char c : s) {
    const auto u = static_cast<unsigned char>(c);
    if (!(std::isalnum(u) || u == '_')) return false;
  }
  return true;
}

std::string quoted(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + "\"";
}

}  // namespace

KeyPath KeyPath::key(const std::string& k) const {
  KeyPath p = *this;
  Segment s;
  s.key = k;
  p.segments_.push_back(s);
  return p;
}

KeyPath KeyPath::index(std::size_t i) const {
  KeyPath p = *this;
  Segment s;
  s.is_index = true;
  s.index = i;
  p.segments_.push_back(s);
  return p;
}

KeyPath KeyPath::parent() const {
  KeyPath p = *this;
  if (!p.segments_.empty()) p.segments_.pop_back();
  return p;
}

std::string KeyPath::str() const {
  if (segments_.empty()) return ".";
  std::string out;
  for (const Segment& s : segments_) {
    if (s.is_index) {
      out += "[" + std::to_string(s.index) + "]";
    } else if (isIdentifier(s.key)) {
      if (!out.empty()) out += '.';
      out += s.key;
    } else {
      out += "[" + quoted(s.key) + "]";
    }
  }
  return out;
}

std::optional<KeyPath> KeyPath::parse(const std::string& text, std::string* error) {
  auto fail = [&](const std::string& why) -> std::optional<KeyPath> {
    if (error) *error = why;
    return std::nullopt;
  };
  KeyPath p;
  std::size_t i = 0;
  const std::size_t n = text.size();
  if (text == ".") return p;
  if (i < n && text[i] == '.') ++i;  // jq's leading dot
  bool expect_key = true;             // at the start, or after '.'
  bool first = true;
  while (i < n) {
    const char c = text[i];
    if (c == '[') {
      ++i;
      if (i < n && text[i] == '"') {
        ++i;
        std::string k;
        bool closed = false;
        while (i < n) {
          if (text[i] == '\\' && i + 1 < n) {
            k += text[i + 1];
            i += 2;
          } else if (text[i] == '"') {
            closed = true;
            ++i;
            break;
          } else {
            k += text[i++];
          }
        }
        if (!closed || i >= n || text[i] != ']') return fail("unterminated [\"...\"] in '" + text + "'");
        ++i;
        p = p.key(k);
      } else {
        std::size_t start = i;
        while (i < n && std::isdigit(static_cast<unsigned char>(text[i]))) ++i;
        if (i == start || i >= n || text[i] != ']')
          return fail("expected a 0-based index like [1] in '" + text + "'");
        if (i - start > 9) return fail("index [" + text.substr(start, i - start) + "] is too large");
        p = p.index(static_cast<std::size_t>(std::stoul(text.substr(start, i - start))));
        ++i;
      }
      expect_key = false;
    } else if (c == '.') {
      if (expect_key) return fail("empty key in '" + text + "'");
      ++i;
      expect_key = true;
      if (i >= n) return fail("'" + text + "' ends with '.'");
    } else {
      if (!expect_key && !first) return fail("expected '.' or '[' in '" + text + "'");
      std::size_t start = i;
      while (i < n && text[i] != '.' && text[i] != '[') ++i;
      const std::string k = text.substr(start, i - start);
      if (!isIdentifier(k)) return fail("'" + k + "' is not a plain key; write it as [\"" + k + "\"]");
      p = p.key(k);
      expect_key = false;
    }
    first = false;
  }
  if (p.isRoot()) return fail("empty key path");
  return p;
}

}  // namespace exosim
