// exosim animate — reading a run output back: CSV, JSON Lines and OpenSim .sto, as
// `exosim run` writes them (docs/config.md, "The trajectory formats"; docs/viewer.md). The
// parsing is motion_file.cpp's, the one reader of time tables (exosim inverse uses it too);
// this file only lays its result out as the viewer's RunTable.
#include <string>
#include <vector>

#include "animate.hpp"
#include "diagnostics.hpp"
#include "motion_file.hpp"

namespace exosim {

int RunTable::find(const std::string& name) const {
  for (std::size_t i = 0; i < columns.size(); ++i)
    if (columns[i] == name) return static_cast<int>(i);
  return -1;
}

bool readRunTable(const std::string& text, const std::string& source, OutputFormat format, RunTable* table,
                  std::vector<std::string>* errors) {
  *table = RunTable{};
  table->source = source;
  Diagnostics diag(source);
  MotionTable m;
  // The file's own form decides how it is read (a .sto's `endheader`, a JSON object, else
  // CSV); a form other than the name's extension (or --format) says is an error, so that a
  // file is never shown as something it is not.
  if (parseMotion(text, &m, &diag, 1)) {
    const char* want = format == OutputFormat::Csv ? "csv" : format == OutputFormat::Sto ? "sto" : "jsonl";
    if (m.format != want)
      diag.error(SourceMark{m.header_line, 1}, std::string(),
                 "the file reads as " + m.format + ", not as the " + want +
                     " its name or --format gives: is this a run output of exosim?");
  }
  if (!diag.empty()) {
    for (const std::string& l : diag.lines()) errors->push_back(l);
    return false;
  }
  const std::size_t nv = m.columns.size();
  table->header_line = m.header_line;
  table->columns.reserve(nv + 1);
  table->columns.push_back("t");  // a .sto's "time" is read as "t"
  table->columns.insert(table->columns.end(), m.columns.begin(), m.columns.end());
  table->column_pos.push_back(m.time_col);
  table->column_pos.insert(table->column_pos.end(), m.column_col.begin(), m.column_col.end());
  table->line = m.line;
  table->values.resize(m.t.size() * (nv + 1));
  for (std::size_t r = 0; r < m.t.size(); ++r) {
    double* row = &table->values[r * (nv + 1)];
    row[0] = m.t[r];
    for (std::size_t c = 0; c < nv; ++c) row[c + 1] = m.values(static_cast<Eigen::Index>(r), static_cast<Eigen::Index>(c));
  }
  return true;
}

}  // namespace exosim
