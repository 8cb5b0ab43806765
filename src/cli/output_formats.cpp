#include "output_formats.hpp"

#include <cctype>
#include <cmath>
#include <cstdio>
#include <limits>
#include <ostream>
#include <stdexcept>

#include "json.hpp"

namespace exosim {

const char* formatName(OutputFormat format) {
  switch (format) {
    case OutputFormat::Csv: return "csv";
    case OutputFormat::JsonLines: return "jsonl";
    case OutputFormat::Sto: return "sto";
  }
  return "csv";
}

std::optional<OutputFormat> formatFromName(const std::string& name) {
  for (OutputFormat f : {OutputFormat::Csv, OutputFormat::JsonLines, OutputFormat::Sto})
    if (name == formatName(f)) return f;
  return std::nullopt;
}

std::optional<OutputFormat> formatFromPath(const std::string& path, std::string* error) {
  if (path == "-") return OutputFormat::Csv;
  const std::size_t slash = path.rfind('/');
  const std::string base = slash == std::string::npos ? path : path.substr(slash + 1);
  const std::size_t dot = base.rfind('.');
  // A leading dot starts a hidden name, not an extension.
  if (dot == std::string::npos || dot == 0) return OutputFormat::Csv;
  std::string ext = base.substr(dot + 1);
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (ext == "csv") return OutputFormat::Csv;
  if (ext == "jsonl" || ext == "ndjson") return OutputFormat::JsonLines;
  if (ext == "sto" || ext == "mot") return OutputFormat::Sto;
  if (error)
    *error = "cannot tell the output format from the extension '." + base.substr(dot + 1) + "' of '" + path +
             "' (.csv, .jsonl, .ndjson, .sto, .mot); give --format csv, jsonl or sto";
  return std::nullopt;
}

namespace {

void checkColumns(const std::vector<std::string>& columns) {
  if (columns.empty() || columns[0] != "t") throw std::invalid_argument("trajectory columns must start with t");
  for (const std::string& c : columns)
    if (c.empty() || c.find_first_of(",\t \"\\\n\r") != std::string::npos)
      throw std::invalid_argument("trajectory column name '" + c + "' cannot be written in every format");
}

/// CSV: a header row, then one row a sample (docs/config.md, "CSV").
class CsvWriter final : public TrajectoryWriter {
 public:
  using TrajectoryWriter::TrajectoryWriter;
  void begin(std::string& out) override {
    for (std::size_t k = 0; k < columns_.size(); ++k) {
      if (k) out += ',';
      out += columns_[k];
    }
    out += '\n';
  }
  void row(const double* v, std::string& out) override {
    for (std::size_t k = 0; k < columns_.size(); ++k) {
      if (k) out += ',';
      appendShortestDecimal(out, v[k]);
    }
    out += '\n';
    ++rows_;
  }
  void end(std::string&) override {}
};

/// JSON Lines: one object a sample, no header (docs/config.md, "JSON Lines").
class JsonLinesWriter final : public TrajectoryWriter {
 public:
  explicit JsonLinesWriter(std::vector<std::string> columns) : TrajectoryWriter(std::move(columns)) {
    for (std::size_t k = 0; k < columns_.size(); ++k)
      keys_.push_back((k ? "," : "{") + JsonWriter::string(columns_[k]) + ":");
  }
  void begin(std::string&) override {}
  void row(const double* v, std::string& out) override {
    for (std::size_t k = 0; k < columns_.size(); ++k) {
      out += keys_[k];
      if (std::isfinite(v[k]))
        appendShortestDecimal(out, v[k]);
      else
        out += "null";  // JSON has no NaN or infinity
    }
    out += "}\n";
    ++rows_;
  }
  void end(std::string&) override {}

 private:
  std::vector<std::string> keys_;
};

/// OpenSim's Storage format, version 1 (docs/config.md, "OpenSim .sto"): the header
/// states the number of rows, so it is end()'s text; the caller writes it before the rows,
/// which it kept aside (headerAtEnd()).
class StoWriter final : public TrajectoryWriter {
 public:
  using TrajectoryWriter::TrajectoryWriter;
  bool headerAtEnd() const override { return true; }
  void begin(std::string&) override {}
  void row(const double* v, std::string& out) override {
    for (std::size_t k = 0; k < columns_.size(); ++k) {
      if (k) out += '\t';
      appendShortestDecimal(out, v[k]);
    }
    out += '\n';
    ++rows_;
  }
  void end(std::string& out) override {
    out += "exosim\nversion=1\nnRows=" + std::to_string(rows_) + "\nnColumns=" + std::to_string(columns_.size()) +
           "\ninDegrees=no\nendheader\ntime";
    for (std::size_t k = 1; k < columns_.size(); ++k) {
      out += '\t';
      out += columns_[k];
    }
    out += '\n';
  }
};

}  // namespace

double estimatedRows(double t_end, double dt_out) {
  if (!(t_end > 0) || !(dt_out > 0)) return 1;
  return std::ceil(t_end / dt_out * (1 - 1e-12)) + 1;
}

double estimatedBytes(OutputFormat format, std::size_t ncolumns, double name_chars, double rows) {
  const double cols = static_cast<double>(ncolumns);
  // JSON Lines: "name": before each number, {} around the row.
  const double per_row = format == OutputFormat::JsonLines ? cols * (kBytesPerNumber + name_chars + 3) + 2
                                                           : cols * kBytesPerNumber;
  return rows * per_row;
}

double estimatedBytes(OutputFormat format, const std::vector<std::string>& columns, double rows) {
  double chars = 0;
  for (const std::string& c : columns) chars += static_cast<double>(c.size());
  const double mean = columns.empty() ? 0.0 : chars / static_cast<double>(columns.size());
  return estimatedBytes(format, columns.size(), mean, rows);
}

std::optional<double> parseSize(const std::string& text) {
  if (text == "none") return std::numeric_limits<double>::infinity();
  std::size_t used = 0;
  double v = 0;
  try {
    v = std::stod(text, &used);
  } catch (const std::exception&) {
    return std::nullopt;
  }
  std::string unit = text.substr(used);
  for (char& c : unit) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  double scale = 1;
  if (unit.empty() || unit == "B") scale = 1;
  else if (unit == "K" || unit == "KB" || unit == "KIB") scale = 1024.0;
  else if (unit == "M" || unit == "MB" || unit == "MIB") scale = 1024.0 * 1024;
  else if (unit == "G" || unit == "GB" || unit == "GIB") scale = 1024.0 * 1024 * 1024;
  else if (unit == "T" || unit == "TB" || unit == "TIB") scale = 1024.0 * 1024 * 1024 * 1024;
  else return std::nullopt;
  if (!(v >= 0) || !std::isfinite(v)) return std::nullopt;
  return v * scale;
}

std::optional<double> maxOutputOption(const std::string& text, std::ostream& err) {
  if (text.empty()) return kDefaultMaxOutput;
  const std::optional<double> v = parseSize(text);
  if (!v)
    err << "exosim: --max-output: expected a size (bytes, or with K, M, G, T: 500M, 10G) or none, found '" << text
        << "'\n";
  return v;
}

std::string formatSize(double bytes) {
  static const char* const units[] = {"bytes", "KiB", "MiB", "GiB", "TiB", "PiB", "EiB"};
  std::size_t u = 0;
  while (bytes >= 1024 && u + 1 < sizeof units / sizeof units[0]) {
    bytes /= 1024;
    ++u;
  }
  char buf[64];
  if (u == 0) std::snprintf(buf, sizeof buf, "%.0f bytes", bytes);
  else std::snprintf(buf, sizeof buf, "%.3g %s", bytes, units[u]);
  return buf;
}

std::unique_ptr<TrajectoryWriter> makeTrajectoryWriter(OutputFormat format, std::vector<std::string> columns) {
  checkColumns(columns);
  switch (format) {
    case OutputFormat::Csv: return std::make_unique<CsvWriter>(std::move(columns));
    case OutputFormat::JsonLines: return std::make_unique<JsonLinesWriter>(std::move(columns));
    case OutputFormat::Sto: return std::make_unique<StoWriter>(std::move(columns));
  }
  throw std::invalid_argument("unknown output format");
}

}  // namespace exosim
