#include "diagnostics.hpp"

#include <algorithm>
#include <cctype>
#include <ostream>
#include <tuple>

namespace exosim {

namespace {
/// The length of the valid UTF-8 sequence at s[i] (1 for ASCII), 0 if it is not one.
std::size_t utf8Length(const std::string& s, std::size_t i) {
  const auto c = static_cast<unsigned char>(s[i]);
  if (c < 0x80) return 1;
  const std::size_t len = c >= 0xc2 && c <= 0xdf ? 2 : c >= 0xe0 && c <= 0xef ? 3 : c >= 0xf0 && c <= 0xf4 ? 4 : 0;
  if (len == 0 || i + len > s.size()) return 0;
  for (std::size_t k = 1; k < len; ++k)
    if ((static_cast<unsigned char>(s[i + k]) & 0xc0) != 0x80) return 0;
  const auto c1 = static_cast<unsigned char>(s[i + 1]);
  if ((c == 0xe0 && c1 < 0xa0) || (c == 0xed && c1 >= 0xa0) || (c == 0xf0 && c1 < 0x90) || (c == 0xf4 && c1 >= 0x90))
    return 0;
  return len;
}

/// Control characters (a quoted key may hold a newline) and bytes that are not UTF-8 (a
/// key of a Latin-1 file) escaped as \xNN, so that every message stays one line of text.
std::string oneLine(const std::string& s) {
  std::string out;
  for (std::size_t i = 0; i < s.size(); ++i) {
    const char ch = s[i];
    const auto c = static_cast<unsigned char>(ch);
    if (c >= 0x80) {
      const std::size_t len = utf8Length(s, i);
      if (len > 0) {
        out.append(s, i, len);
        i += len - 1;
      } else {
        static const char* const hex = "0123456789abcdef";
        out += "\\x";
        out += hex[c >> 4];
        out += hex[c & 15];
      }
    } else if (c == '\n') {
      out += "\\n";
    } else if (c == '\t') {
      out += "\\t";
    } else if (c < 0x20 || c == 0x7f) {
      static const char* const hex = "0123456789abcdef";
      out += "\\x";
      out += hex[c >> 4];
      out += hex[c & 15];
    } else {
      out += ch;
    }
  }
  return out;
}
}  // namespace

std::string overrideLabel(int origin) { return "<--set " + std::to_string(origin) + ">"; }

std::string formatDiagnostic(const std::string& source_in, const Diagnostic& d_in) {
  const std::string source = oneLine(!d_in.file.empty()     ? d_in.file
                                     : d_in.mark.origin > 0 ? overrideLabel(d_in.mark.origin)
                                                            : source_in);
  const Diagnostic d{d_in.mark, oneLine(d_in.path), oneLine(d_in.message), d_in.file, d_in.anchor, d_in.io};
  std::string out = source;
  if (d.mark.known()) {
    out += ":" + std::to_string(d.mark.line) + ":" + std::to_string(d.mark.column);
  }
  if (!out.empty()) out += ": ";
  if (!d.path.empty()) out += d.path + ": ";
  return out + d.message;
}

std::vector<Diagnostic> Diagnostics::sorted() const {
  std::vector<Diagnostic> v = items_;
  auto key = [](const Diagnostic& d) {
    const SourceMark at = d.file.empty() ? d.mark : d.anchor;
    const SourceMark inner = d.file.empty() ? SourceMark{} : d.mark;
    // The config file's messages first, then those of each --set in order.
    return std::make_tuple(at.origin, !at.known(), at.line, at.column, !d.file.empty(),
                           inner.line, inner.column);
  };
  std::stable_sort(v.begin(), v.end(),
                   [&](const Diagnostic& a, const Diagnostic& b) { return key(a) < key(b); });
  std::vector<Diagnostic> out;
  for (const Diagnostic& d : v) {
    const bool repeat = std::any_of(out.begin(), out.end(), [&](const Diagnostic& o) {
      return o.mark.line == d.mark.line && o.mark.column == d.mark.column &&
             o.mark.origin == d.mark.origin && o.path == d.path &&
             o.message == d.message && o.file == d.file;
    });
    if (!repeat) out.push_back(d);
  }
  return out;
}

std::vector<std::string> Diagnostics::lines() const {
  std::vector<std::string> out;
  for (const Diagnostic& d : sorted()) out.push_back(formatDiagnostic(source_, d));
  return out;
}

void Diagnostics::print(std::ostream& os) const {
  for (const std::string& l : lines()) os << l << '\n';
}

SourceMark SourceMarks::find(const KeyPath& path) const {
  KeyPath p = path;
  while (true) {
    auto it = marks_.find(p.str());
    if (it != marks_.end()) return it->second;
    if (p.isRoot()) return {};
    p = p.parent();
  }
}

namespace {
std::string lower(const std::string& s) {
  std::string o = s;
  for (char& c : o) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return o;
}
}  // namespace

std::size_t editDistance(const std::string& a_in, const std::string& b_in) {
  const std::string a = lower(a_in), b = lower(b_in);
  const std::size_t n = a.size(), m = b.size();
  std::vector<std::vector<std::size_t>> d(n + 1, std::vector<std::size_t>(m + 1));
  for (std::size_t i = 0; i <= n; ++i) d[i][0] = i;
  for (std::size_t j = 0; j <= m; ++j) d[0][j] = j;
  for (std::size_t i = 1; i <= n; ++i)
    for (std::size_t j = 1; j <= m; ++j) {
      const std::size_t cost = a[i - 1] == b[j - 1] ? 0 : 1;
      d[i][j] = std::min({d[i - 1][j] + 1, d[i][j - 1] + 1, d[i - 1][j - 1] + cost});
      if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1])
        d[i][j] = std::min(d[i][j], d[i - 2][j - 2] + 1);
    }
  return d[n][m];
}

std::string didYouMean(const std::string& word, const std::vector<std::string>& candidates) {
  if (word.empty()) return "";
  // Allowed distance grows with the word: 1 up to 5 letters, 2 up to 9, then 3.
  const std::size_t allowed = word.size() <= 5 ? 1 : word.size() <= 9 ? 2 : 3;
  std::string best;
  std::size_t best_d = allowed + 1;
  for (const std::string& c : candidates) {
    const std::size_t d = editDistance(word, c);
    if (d < best_d) {
      best_d = d;
      best = c;
    }
  }
  if (!best.empty()) return best;
  if (word.size() < 3) return "";
  const std::string w = lower(word);
  std::string only;
  for (const std::string& c : candidates)
    if (lower(c).find(w) != std::string::npos) {
      if (!only.empty()) return "";  // ambiguous
      only = c;
    }
  return only;
}

}  // namespace exosim
