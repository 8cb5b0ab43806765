// exosim — the trajectory formats of `exosim run`: CSV, JSON Lines and OpenSim's .sto
// (docs/config.md, "The trajectory formats"). A writer only turns rows of numbers into
// text; where the text goes (a file written atomically, standard output) is OutputFile's
// business (output_file.hpp).
#pragma once

#include <cstddef>
#include <iosfwd>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace exosim {

enum class OutputFormat { Csv, JsonLines, Sto };

/// "csv", "jsonl", "sto": the names `--format` takes.
const char* formatName(OutputFormat format);
std::optional<OutputFormat> formatFromName(const std::string& name);

/// The format an output path implies (docs/config.md, "Choosing the format"): "-" and a
/// name without an extension give CSV; .csv CSV; .jsonl and .ndjson JSON Lines; .sto and
/// .mot OpenSim's format (letter case ignored). Any other extension: nullopt, `error` set.
std::optional<OutputFormat> formatFromPath(const std::string& path, std::string* error);

/// Turns the samples of a run into the text of one format. Each call appends to `out`
/// the text that may be written now; the caller writes it and clears `out`.
class TrajectoryWriter {
 public:
  explicit TrajectoryWriter(std::vector<std::string> columns) : columns_(std::move(columns)) {}
  virtual ~TrajectoryWriter() = default;
  TrajectoryWriter(const TrajectoryWriter&) = delete;
  TrajectoryWriter& operator=(const TrajectoryWriter&) = delete;

  /// Before the first row.
  virtual void begin(std::string& out) = 0;
  /// One sample: columns().size() values, in the columns' order (the first is t).
  virtual void row(const double* values, std::string& out) = 0;
  /// After the last row (also after a failed or interrupted run: the rows so far).
  virtual void end(std::string& out) = 0;

  const std::vector<std::string>& columns() const { return columns_; }
  long rows() const { return rows_; }
  /// True when the text of end() must come before the rows (OpenSim's header states the
  /// number of rows): the caller then keeps the rows' text aside, in a Spool
  /// (output_file.hpp), rather than in memory, and writes end()'s text, then the rows.
  virtual bool headerAtEnd() const { return false; }

 protected:
  std::vector<std::string> columns_;
  long rows_ = 0;
};

// ---- the size of a run's output (docs/config.md, "Output size") ------------------------

/// The default of `--max-output`: 2 GiB.
constexpr double kDefaultMaxOutput = 2.0 * 1024 * 1024 * 1024;
/// Bytes a number takes in the estimate: shortest decimals of a run's doubles are mostly
/// 17 to 22 characters, and a separator.
constexpr double kBytesPerNumber = 22;

/// The number of rows of a run (t = 0, dt_out, ..., and t_end).
double estimatedRows(double t_end, double dt_out);
/// The estimated size in bytes of `rows` rows of these columns in `format` (JSON Lines
/// also repeats each column's name on every row).
double estimatedBytes(OutputFormat format, const std::vector<std::string>& columns, double rows);
/// The same from the number of columns, names of `name_chars` characters on average.
double estimatedBytes(OutputFormat format, std::size_t ncolumns, double name_chars, double rows);

/// A size as `--max-output` takes it: a number of bytes with an optional suffix K, M, G, T
/// (powers of 1024; KiB, MB... accepted too), or "none" (no limit: infinity). nullopt if bad.
std::optional<double> parseSize(const std::string& text);
/// The value of `--max-output` (run, validate): "" is kDefaultMaxOutput; a bad one is
/// nullopt after "exosim: --max-output: expected a size ..." on `err`.
std::optional<double> maxOutputOption(const std::string& text, std::ostream& err);
/// "2.6 GB"-style, powers of 1024 (KiB, MiB, GiB, TiB), 3 significant digits.
std::string formatSize(double bytes);

/// The writer of `format` for these column names (the first must be "t"; no name may
/// contain a comma, a tab, a space, a quote or a backslash: std::invalid_argument, a bug).
std::unique_ptr<TrajectoryWriter> makeTrajectoryWriter(OutputFormat format, std::vector<std::string> columns);

}  // namespace exosim
