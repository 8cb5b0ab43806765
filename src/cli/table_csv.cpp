#include "table_csv.hpp"

#include <cctype>
#include <cmath>
#include <regex>
#include <stdexcept>

#include "json.hpp"
#include "schema.hpp"

namespace exosim {

namespace {

struct Cell {
  std::string text;  ///< trimmed
  int column = 1;    ///< 1-based column of its first character (of the cell, if empty)
};

bool isBlank(char c) { return c == ' ' || c == '\t'; }

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

std::string clip(const std::string& s) {
  if (s.size() <= 40) return s;
  return s.substr(0, 40) + "...";
}

enum class CellKind { Number, NonFinite, NotANumber };

/// A number as YAML's core schema writes it (parseNumber), or the spellings of NaN and
/// infinity that other programs write ("nan", "inf", "-Infinity"), which are non-finite.
CellKind readCell(const std::string& t, double* v) {
  if (parseNumber(t, v) == NumberParse::Ok) return std::isfinite(*v) ? CellKind::Number : CellKind::NonFinite;
  std::string w = lower(t);
  if (!w.empty() && (w[0] == '+' || w[0] == '-')) w = w.substr(1);
  if (w == "nan" || w == "inf" || w == "infinity") return CellKind::NonFinite;
  return CellKind::NotANumber;
}

/// Splits one line (comment removed) into cells.
std::vector<Cell> splitCells(const std::string& line) {
  std::vector<Cell> cells;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = line.find(',', start);
    const std::size_t end = comma == std::string::npos ? line.size() : comma;
    std::size_t a = start, b = end;
    while (a < b && isBlank(line[a])) ++a;
    while (b > a && isBlank(line[b - 1])) --b;
    cells.push_back({line.substr(a, b - a), static_cast<int>((a < b ? a : start) + 1)});
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return cells;
}

const char* const kColumnName[2] = {"column 1 (time [s])", "column 2 (value)"};

class Collector {
 public:
  explicit Collector(std::vector<CsvError>& out) : out_(out) {}
  void error(SourceMark m, const std::string& msg) {
    ++count_;
    if (count_ <= kMaxCsvErrors) {
      out_.push_back({m, msg});
    } else if (!overflow_mark_.known()) {
      overflow_mark_ = m;
    }
  }
  void finish() {
    if (count_ > kMaxCsvErrors)
      out_.push_back({overflow_mark_, "and " + std::to_string(count_ - kMaxCsvErrors) +
                                          " more errors in this file (not shown)"});
  }
  std::size_t count() const { return count_; }

 private:
  std::vector<CsvError>& out_;
  std::size_t count_ = 0;
  SourceMark overflow_mark_;
};

}  // namespace

std::vector<CsvError> parseTableCsv(const std::string& text_in, bool periodic, CsvRows* rows) {
  std::vector<CsvError> errors;
  Collector err(errors);
  *rows = CsvRows();
  std::string text = text_in;
  if (text.compare(0, 3, "\xEF\xBB\xBF") == 0) text = text.substr(3);  // UTF-8 BOM

  bool first_content = true;
  int line_no = 0;
  int last_line = 0;
  std::size_t pos = 0;
  while (pos <= text.size()) {
    std::size_t nl = text.find('\n', pos);
    if (nl == std::string::npos) nl = text.size();
    std::string line = text.substr(pos, nl - pos);
    ++line_no;
    const bool at_end = nl >= text.size();
    pos = nl + 1;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    const std::size_t hash = line.find('#');
    if (hash != std::string::npos) line.erase(hash);
    bool blank = true;
    for (char c : line) blank = blank && isBlank(c);
    if (blank) {
      if (at_end) break;
      continue;
    }
    last_line = line_no;
    const std::vector<Cell> cells = splitCells(line);
    // A line without a comma but with a ';' is a table written with another separator
    // (a spreadsheet's export in a locale with decimal commas): said once, at the ';'.
    const std::size_t semicolon = cells.size() == 1 ? line.find(';') : std::string::npos;
    if (first_content) {
      first_content = false;
      bool any_number = false;
      for (const Cell& c : cells) {
        double v = 0;
        any_number = any_number || readCell(c.text, &v) != CellKind::NotANumber;
      }
      if (semicolon != std::string::npos) {
        // "0;1" is no number: judge a header by the cells between the semicolons.
        std::size_t start = 0;
        while (!any_number && start <= line.size()) {
          std::size_t end = line.find(';', start);
          if (end == std::string::npos) end = line.size();
          std::size_t a = start, b = end;
          while (a < b && isBlank(line[a])) ++a;
          while (b > a && isBlank(line[b - 1])) --b;
          double v = 0;
          any_number = readCell(line.substr(a, b - a), &v) != CellKind::NotANumber;
          start = end + 1;
        }
      }
      if (!any_number) {
        if (at_end) break;
        continue;  // a header line
      }
    }
    if (semicolon != std::string::npos) {
      err.error({line_no, static_cast<int>(semicolon + 1)},
                "the table uses ';' as separator; tables are comma-separated "
                "(docs/config.md, \"Signals\")");
      break;
    }
    if (cells.size() != 2) {
      const SourceMark m{line_no, cells.size() > 2 ? cells[2].column : 1};
      err.error(m, "expected 2 columns (time [s], value) separated by a comma, found " +
                       std::to_string(cells.size()));
      if (at_end) break;
      continue;
    }
    double vals[2] = {0, 0};
    bool ok = true;
    for (int k = 0; k < 2; ++k) {
      const Cell& c = cells[static_cast<std::size_t>(k)];
      const SourceMark m{line_no, c.column};
      if (c.text.empty()) {
        err.error(m, std::string(kColumnName[k]) + ": empty cell; expected a number");
        ok = false;
        continue;
      }
      switch (readCell(c.text, &vals[k])) {
        case CellKind::Number: break;
        case CellKind::NonFinite:
          err.error(m, std::string(kColumnName[k]) + ": must be a finite number, found " + clip(c.text));
          ok = false;
          break;
        case CellKind::NotANumber:
          err.error(m, std::string(kColumnName[k]) + ": expected a number, found '" + clip(c.text) + "'");
          ok = false;
          break;
      }
    }
    if (ok) {
      const SourceMark tm{line_no, cells[0].column};
      if (!rows->t.empty() && !(vals[0] > rows->t.back())) {
        err.error(tm, "times must increase strictly: " + shortestDecimal(vals[0]) +
                          " s follows " + shortestDecimal(rows->t.back()) + " s (line " +
                          std::to_string(rows->t_mark.back().line) + ")");
      } else if (!rows->t.empty() && !std::isfinite(vals[0] - rows->t.front())) {
        err.error(tm, "the table's time span from " + shortestDecimal(rows->t.front()) + " s to " +
                          shortestDecimal(vals[0]) + " s is too large for a double");
      } else {
        rows->t.push_back(vals[0]);
        rows->v.push_back(vals[1]);
        rows->t_mark.push_back(tm);
        rows->v_mark.push_back({line_no, cells[1].column});
      }
    }
    if (at_end) break;
  }

  if (err.count() == 0) {
    if (rows->t.size() < 2) {
      const SourceMark m = rows->t.empty() ? SourceMark{last_line > 0 ? last_line : 1, 1} : rows->t_mark[0];
      err.error(m, "a table needs at least 2 rows (time [s], value), found " +
                       std::to_string(rows->t.size()));
    } else if (periodic) {
      const double a = rows->v.front(), b = rows->v.back();
      if (std::abs(a - b) > 1e-12 * (1.0 + std::abs(a)))
        err.error(rows->v_mark.back(),
                  "a periodic table must end on its first value " + shortestDecimal(a) +
                      " (line " + std::to_string(rows->v_mark.front().line) + "), found " +
                      shortestDecimal(b));
    }
  }
  err.finish();
  return errors;
}

std::shared_ptr<const exodyn::Table> makeTable(const std::string& text,
                                               exodyn::Table::Interpolation interpolation,
                                               bool periodic, std::vector<CsvError>* errors) {
  CsvRows rows;
  *errors = parseTableCsv(text, periodic, &rows);
  if (!errors->empty()) return nullptr;
  try {
    return std::make_shared<const exodyn::Table>(rows.t, rows.v, interpolation, periodic);
  } catch (const std::invalid_argument& e) {
    // "table row K: ..." names a 1-based row: locate it; otherwise the first row.
    const std::string what = e.what();
    SourceMark m = rows.t_mark.empty() ? SourceMark{1, 1} : rows.t_mark.front();
    std::string msg = what;
    std::smatch match;
    static const std::regex row_re("^table row ([0-9]+): (.*)$");
    if (std::regex_match(what, match, row_re)) {
      const std::size_t k = std::stoul(match[1].str());
      if (k >= 1 && k <= rows.t_mark.size()) m = rows.t_mark[k - 1];
      msg = match[2].str();
    }
    errors->push_back({m, msg});
    return nullptr;
  }
}

}  // namespace exosim
