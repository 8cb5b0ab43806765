// exosim — time tables read back: motion files and run outputs (motion_file.hpp).
#include "motion_file.hpp"

#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <map>

#include "json.hpp"
#include "table_csv.hpp"

namespace exosim {

int MotionTable::columnIndex(const std::string& name) const {
  for (std::size_t k = 0; k < columns.size(); ++k)
    if (columns[k] == name) return static_cast<int>(k);
  return -1;
}

namespace {

struct Cell {
  std::string text;
  int col;  ///< 1-based column of its first character
};

std::string trim(const std::string& s) {
  std::size_t a = 0, b = s.size();
  while (a < b && (s[a] == ' ' || s[a] == '\t' || s[a] == '\r')) ++a;
  while (b > a && (s[b - 1] == ' ' || s[b - 1] == '\t' || s[b - 1] == '\r')) --b;
  return s.substr(a, b - a);
}

/// Lines without their ends (CRLF accepted), a UTF-8 byte order mark dropped.
std::vector<std::string> splitLines(const std::string& text) {
  std::vector<std::string> lines;
  std::size_t start = text.compare(0, 3, "\xEF\xBB\xBF") == 0 ? 3 : 0;
  while (start <= text.size()) {
    std::size_t end = text.find('\n', start);
    if (end == std::string::npos) end = text.size();
    std::string line = text.substr(start, end - start);
    if (!line.empty() && line.back() == '\r') line.pop_back();
    lines.push_back(line);
    if (end == text.size()) break;
    start = end + 1;
  }
  return lines;
}

/// Cells separated by `sep` (',' for CSV; 0: any run of spaces and tabs).
std::vector<Cell> splitCells(const std::string& line, char sep) {
  std::vector<Cell> cells;
  if (sep == 0) {
    std::size_t k = 0;
    while (k < line.size()) {
      while (k < line.size() && (line[k] == ' ' || line[k] == '\t')) ++k;
      if (k >= line.size()) break;
      const std::size_t a = k;
      while (k < line.size() && line[k] != ' ' && line[k] != '\t') ++k;
      cells.push_back({line.substr(a, k - a), static_cast<int>(a) + 1});
    }
    return cells;
  }
  std::size_t a = 0;
  while (true) {
    const std::size_t b = line.find(sep, a);
    const std::string raw = line.substr(a, b == std::string::npos ? std::string::npos : b - a);
    std::size_t lead = 0;
    while (lead < raw.size() && (raw[lead] == ' ' || raw[lead] == '\t')) ++lead;
    cells.push_back({trim(raw), static_cast<int>(a + lead) + 1});
    if (b == std::string::npos) break;
    a = b + 1;
  }
  return cells;
}

bool parseFinite(const std::string& s, double* v) {
  if (s.empty()) return false;
  errno = 0;
  char* end = nullptr;
  *v = std::strtod(s.c_str(), &end);
  return end == s.c_str() + s.size() && errno != ERANGE && std::isfinite(*v);
}

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

class Parser {
 public:
  Parser(MotionTable* out, Diagnostics* diag) : out_(*out), diag_(*diag) {}

  bool error(int line, int col, const std::string& msg) {
    if (diag_.size() < kMaxCsvErrors) diag_.error(SourceMark{line, col}, std::string(), msg);
    return false;
  }

  /// The header's names: the first is the time.
  bool header(const std::vector<Cell>& cells, int line) {
    if (cells.empty() || !(lower(cells[0].text) == "t" || lower(cells[0].text) == "time"))
      return error(line, cells.empty() ? 1 : cells[0].col,
                   "expected a header row whose first column is the time, named 't' or 'time', found '" +
                       (cells.empty() ? std::string() : cells[0].text) + "'");
    out_.header_line = line;
    out_.time_col = cells[0].col;
    std::map<std::string, int> seen;
    for (std::size_t k = 1; k < cells.size(); ++k) {
      const std::string& name = cells[k].text;
      if (name.empty()) return error(line, cells[k].col, "column " + std::to_string(k + 1) + " has no name");
      if (seen.count(name))
        return error(line, cells[k].col,
                     "duplicate column '" + name + "' (first as column " + std::to_string(seen[name] + 1) + ")");
      seen[name] = static_cast<int>(k);
      out_.columns.push_back(name);
      out_.column_col.push_back(cells[k].col);
    }
    return true;
  }

  /// One data row of numbers.
  bool row(const std::vector<Cell>& cells, int line) {
    const std::size_t want = out_.columns.size() + 1;
    if (cells.size() != want)
      return error(line, 1,
                   "found " + std::to_string(cells.size()) + " cells, but the header (line " +
                       std::to_string(out_.header_line) + ") names " + std::to_string(want) + " columns (the time and " +
                       std::to_string(want - 1) + " more)");
    bool ok = true;
    std::vector<double> v(want);
    for (std::size_t k = 0; k < want; ++k) {
      if (parseFinite(cells[k].text, &v[k])) continue;
      const std::string name = k == 0 ? std::string("time") : out_.columns[k - 1];
      ok = error(line, cells[k].col,
                 "column '" + name + "': expected a finite number, found '" + cells[k].text + "'");
    }
    if (!ok) return false;
    if (!out_.t.empty() && !(v[0] > out_.t.back()))
      return error(line, cells[0].col,
                   "times must increase strictly: " + shortestDecimal(v[0]) + " follows " +
                       shortestDecimal(out_.t.back()) + " (line " + std::to_string(out_.line.back()) + ")");
    out_.t.push_back(v[0]);
    rows_.push_back(std::vector<double>(v.begin() + 1, v.end()));
    out_.line.push_back(line);
    return true;
  }

  /// A flat JSON object {"name": number, ...} (exosim's JSON Lines).
  bool jsonRow(const std::string& s, int line) {
    std::vector<Cell> names, values;
    std::size_t k = 0;
    auto ws = [&]() { while (k < s.size() && (s[k] == ' ' || s[k] == '\t')) ++k; };
    ws();
    if (k >= s.size() || s[k] != '{') return error(line, static_cast<int>(k) + 1, "expected a JSON object '{'");
    ++k;
    while (true) {
      ws();
      if (k < s.size() && s[k] == '}' && names.empty()) { ++k; break; }
      if (k >= s.size() || s[k] != '"') return error(line, static_cast<int>(k) + 1, "expected a quoted column name");
      const std::size_t a = ++k;
      while (k < s.size() && s[k] != '"') ++k;
      if (k >= s.size()) return error(line, static_cast<int>(a), "unterminated name");
      names.push_back({s.substr(a, k - a), static_cast<int>(a)});
      ++k;
      ws();
      if (k >= s.size() || s[k] != ':') return error(line, static_cast<int>(k) + 1, "expected ':'");
      ++k;
      ws();
      const std::size_t b = k;
      while (k < s.size() && s[k] != ',' && s[k] != '}' && s[k] != ' ') ++k;
      values.push_back({s.substr(b, k - b), static_cast<int>(b) + 1});
      ws();
      if (k < s.size() && s[k] == ',') { ++k; continue; }
      if (k < s.size() && s[k] == '}') { ++k; break; }
      return error(line, static_cast<int>(k) + 1, "expected ',' or '}'");
    }
    if (out_.t.empty() && out_.columns.empty() && !header(names, line)) return false;
    if (names.size() != out_.columns.size() + 1)
      return error(line, 1, "expected the " + std::to_string(out_.columns.size() + 1) +
                                " keys of the first line, found " + std::to_string(names.size()));
    for (std::size_t c = 1; c < names.size(); ++c)
      if (names[c].text != out_.columns[c - 1])
        return error(line, names[c].col, "expected key '" + out_.columns[c - 1] + "' (as on the first line), found '" +
                                             names[c].text + "'");
    return row(values, line);
  }

  void finish() {
    out_.values.resize(static_cast<Eigen::Index>(rows_.size()), static_cast<Eigen::Index>(out_.columns.size()));
    for (std::size_t r = 0; r < rows_.size(); ++r)
      for (std::size_t c = 0; c < out_.columns.size(); ++c)
        out_.values(static_cast<Eigen::Index>(r), static_cast<Eigen::Index>(c)) = rows_[r][c];
  }

 private:
  MotionTable& out_;
  Diagnostics& diag_;
  std::vector<std::vector<double>> rows_;
};

}  // namespace

bool parseMotion(const std::string& text, MotionTable* out, Diagnostics* diag, std::size_t min_samples) {
  const std::vector<std::string> lines = splitLines(text);
  Parser p(out, diag);
  std::size_t endheader = lines.size();
  for (std::size_t k = 0; k < lines.size() && k < 1000; ++k)
    if (trim(lines[k]) == "endheader") {
      endheader = k;
      break;
    }
  std::size_t first = 0;
  while (first < lines.size() && trim(lines[first]).empty()) ++first;
  if (first == lines.size()) {
    p.error(1, 1, "the file is empty: expected a header row with the column names");
    return false;
  }
  if (endheader < lines.size()) {  // OpenSim Storage (.sto, .mot)
    out->format = "sto";
    for (std::size_t k = 0; k < endheader; ++k) {
      const std::string l = lower(trim(lines[k]));
      if (l.rfind("indegrees=", 0) == 0) {
        const std::string v = l.substr(10);
        if (v != "yes" && v != "no") {
          p.error(static_cast<int>(k) + 1, 11, "inDegrees must be yes or no, found '" + trim(lines[k]).substr(10) + "'");
          return false;
        }
        out->in_degrees = v == "yes";
        out->degrees_declared = true;
      }
    }
    std::size_t h = endheader + 1;
    while (h < lines.size() && trim(lines[h]).empty()) ++h;
    if (h == lines.size()) {
      p.error(static_cast<int>(endheader) + 1, 1, "no column labels after endheader");
      return false;
    }
    if (!p.header(splitCells(lines[h], 0), static_cast<int>(h) + 1)) return false;
    for (std::size_t k = h + 1; k < lines.size(); ++k)
      if (!trim(lines[k]).empty()) p.row(splitCells(lines[k], 0), static_cast<int>(k) + 1);
  } else if (trim(lines[first])[0] == '{') {
    out->format = "jsonl";
    for (std::size_t k = first; k < lines.size(); ++k)
      if (!trim(lines[k]).empty()) p.jsonRow(lines[k], static_cast<int>(k) + 1);
  } else {
    out->format = "csv";
    bool have_header = false;
    for (std::size_t k = first; k < lines.size(); ++k) {
      std::string l = lines[k];
      const std::size_t hash = l.find('#');
      if (hash != std::string::npos) l.erase(hash);
      if (trim(l).empty()) continue;
      if (!have_header) {
        if (!p.header(splitCells(l, ','), static_cast<int>(k) + 1)) return false;
        have_header = true;
        continue;
      }
      p.row(splitCells(l, ','), static_cast<int>(k) + 1);
    }
  }
  if (!diag->empty()) return false;
  if (out->t.empty()) {
    p.error(out->header_line, 1, "no rows after the column names: the table has no sample");
    return false;
  }
  if (out->t.size() < min_samples) {
    p.error(out->line.back(), 1,
            "expected at least " + std::to_string(min_samples) + " samples, found " + std::to_string(out->t.size()));
    return false;
  }
  p.finish();
  return true;
}

}  // namespace exosim
