// exosim — the CSV files of `table` signals (docs/config.md, "Tables"): two columns, time
// [s] and value, an optional header line, `#` comments. Every error is reported with its
// line and column in the CSV file.
#pragma once

#include <cstddef>
#include <memory>
#include <string>
#include <vector>

#include <exodyn/inputs.hpp>

#include "diagnostics.hpp"

namespace exosim {

/// One message about a CSV file, at a 1-based position in it.
struct CsvError {
  SourceMark mark;
  std::string message;
};

/// The rows of a table file, as read.
struct CsvRows {
  std::vector<double> t, v;
  std::vector<SourceMark> t_mark, v_mark;  ///< where each row's time and value are
};

/// At most this many errors are reported per file; one more message then says how many
/// were left out.
constexpr std::size_t kMaxCsvErrors = 20;

/// Parses `text` (the contents of a table file). The format: one row per line, two cells
/// separated by a comma (spaces and tabs around cells are ignored), `#` starts a comment
/// that runs to the end of the line, blank lines are ignored, a UTF-8 byte order mark and
/// CRLF line ends are accepted. The first non-blank line is a header, and skipped, if none
/// of its cells is a number. Checks: exactly 2 cells a row, each a finite number, times
/// strictly increasing over a span that a double holds, at least 2 rows, and (when
/// `periodic`) the last value equal to the first (as exodyn::Table demands). Returns every error found (up to kMaxCsvErrors + 1),
/// in file order; `rows` holds the rows that could be read.
std::vector<CsvError> parseTableCsv(const std::string& text, bool periodic, CsvRows* rows);

/// parseTableCsv, then exodyn::Table. An exception of exodyn::Table (a check it makes that
/// the parser did not) is located by the row it names. Returns nullptr if there is any error.
std::shared_ptr<const exodyn::Table> makeTable(const std::string& text,
                                               exodyn::Table::Interpolation interpolation,
                                               bool periodic, std::vector<CsvError>* errors);

}  // namespace exosim
