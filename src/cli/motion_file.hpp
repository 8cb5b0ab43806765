// exosim — time tables read back: the motion files of `exosim inverse` (docs/config.md,
// "exosim inverse") and the run outputs of `exosim animate` (docs/viewer.md), one reader for
// both: exosim's own run output (CSV, JSON Lines, .sto), a CSV of time and coordinates, or
// OpenSim's .mot/.sto (Storage: a header ending in `endheader`, `inDegrees=yes|no`,
// tab-separated columns). Every error is located: file:line:col and the column's name.
#pragma once

#include <Eigen/Core>

#include <string>
#include <vector>

#include "diagnostics.hpp"

namespace exosim {

/// A motion file as read: a time column and named value columns.
struct MotionTable {
  std::string format;                ///< "csv", "jsonl" or "sto"
  std::vector<std::string> columns;  ///< the value columns' names, in file order (time excluded)
  std::vector<double> t;             ///< strictly increasing
  Eigen::MatrixXd values;            ///< samples × columns
  std::vector<int> line;             ///< each sample's line in the file (1-based)
  int header_line = 1;               ///< the line of the column names (JSON Lines: the first object)
  int time_col = 1;                  ///< the 1-based column of the time's name on that line
  std::vector<int> column_col;       ///< the 1-based column of each value column's name
  bool in_degrees = false;           ///< a Storage header said inDegrees=yes
  bool degrees_declared = false;     ///< a Storage header had inDegrees at all
  int columnIndex(const std::string& name) const;  ///< -1 if absent
};

/// Parses `text`, the contents of `source`. The format is recognised from the text: a line
/// `endheader` (Storage), a first line starting with `{` (JSON Lines), else CSV with a
/// header row. The first column is the time (named t or time). At least `min_samples` rows
/// (exosim inverse differentiates: 2; exosim animate: 1). Reports into `diag` (at most
/// kMaxCsvErrors messages) and returns false on any error.
bool parseMotion(const std::string& text, MotionTable* out, Diagnostics* diag, std::size_t min_samples = 2);

}  // namespace exosim
