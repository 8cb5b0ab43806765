// exosim — the trajectory formats of `exosim run`: CSV, JSON Lines and OpenSim's .sto
// (docs/config.md, "The trajectory formats"). A writer only turns rows of numbers into
// text; where the text goes (a file written atomically, standard output) is OutputFile's
// business (output_file.hpp).
#pragma once

#include <cstddef>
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

 protected:
  std::vector<std::string> columns_;
  long rows_ = 0;
};

/// The writer of `format` for these column names (the first must be "t"; no name may
/// contain a comma, a tab, a space, a quote or a backslash: std::invalid_argument, a bug).
std::unique_ptr<TrajectoryWriter> makeTrajectoryWriter(OutputFormat format, std::vector<std::string> columns);

}  // namespace exosim
