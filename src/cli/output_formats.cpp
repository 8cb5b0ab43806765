#include "output_formats.hpp"

#include <cctype>
#include <cmath>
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
/// states the number of rows, so the rows are kept until end().
class StoWriter final : public TrajectoryWriter {
 public:
  using TrajectoryWriter::TrajectoryWriter;
  void begin(std::string&) override {}
  void row(const double* v, std::string&) override {
    for (std::size_t k = 0; k < columns_.size(); ++k) {
      if (k) body_ += '\t';
      appendShortestDecimal(body_, v[k]);
    }
    body_ += '\n';
    ++rows_;
  }
  void end(std::string& out) override {
    std::string header = "exosim\nversion=1\nnRows=" + std::to_string(rows_) +
                         "\nnColumns=" + std::to_string(columns_.size()) + "\ninDegrees=no\nendheader\ntime";
    for (std::size_t k = 1; k < columns_.size(); ++k) {
      header += '\t';
      header += columns_[k];
    }
    header += '\n';
    // The body can be as large as the file: move it rather than copy it.
    body_.insert(0, header);
    if (out.empty())
      out.swap(body_);
    else
      out += body_;
    std::string().swap(body_);
  }

 private:
  std::string body_;
};

}  // namespace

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
