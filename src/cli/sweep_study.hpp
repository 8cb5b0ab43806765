// exosim sweep — a design study (docs/sweep.md): the study file read against its key tables
// (located messages, as for configs: diagnostics.hpp), its parameters, the design (grid,
// random, Latin hypercube) expanded into design points, each with a stable run id, the
// sharding by id, and the results table's text (typed CSV header, rows). No simulation here:
// the runs are sweep_run.hpp's. Internal to exosim_core (uses yaml-cpp).
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "diagnostics.hpp"
#include "inverse_core.hpp"

namespace exosim {

/// One value of a parameter: the text of its `--set` VALUE, and the number when it is one.
struct StudyValue {
  std::string text;  ///< the YAML of the --set value (numbers: the shortest decimal that reads back)
  double number = 0.0;
  bool is_number = false;
  std::string cell;  ///< as the table shows it: `text` for a number, the string itself else
};

/// A parameter: a `--set` key path and the values it takes (docs/sweep.md, "Parameters").
struct StudyParameter {
  std::string path;  ///< the key path (KeyPath::str())
  std::string name;  ///< its column in the table (default: the path)
  enum class Kind { Values, Range, Distribution } kind = Kind::Values;
  /// The discrete levels: `values`, or a `range`'s `steps` points. Empty: continuous.
  std::vector<StudyValue> levels;
  enum class Dist { Uniform, LogUniform, Normal } dist = Dist::Uniform;
  double a = 0.0, b = 0.0;  ///< low/high (uniform, log-uniform, a range without steps); mean/sd (normal)
  bool numeric = true;      ///< every value a number (the column's type f64, else str)
  SourceMark mark;          ///< the parameter's item in the study
  /// The value at probability u in (0, 1): level floor(u k) of k levels, or the inverse CDF.
  StudyValue quantile(double u) const;
};

enum class DesignType { Grid, Random, Lhs };

struct StudyDesign {
  DesignType type = DesignType::Grid;
  long samples = 0;         ///< random, lhs
  std::uint64_t seed = 0;   ///< random, lhs
};

/// The study's `inverse` (docs/sweep.md, "Inverse dynamics"): each run's inverse dynamics
/// of a motion, as `exosim inverse CONFIG --motion FILE` with these settings.
struct StudyInverse {
  std::string motion;        ///< the motion file, resolved against the study file's directory
  SourceMark mark;           ///< the `inverse` key's value
  SourceMark motion_mark;    ///< the `motion` key's value
  InverseSettings settings;  ///< map, angles, coordinates, filter_hz, filter_order, stencil
};

/// A loaded study: everything is checked but the config itself (sweep_run.hpp's checkStudy).
struct Study {
  std::string source;       ///< the study file as given
  std::string config;       ///< `config`, resolved against the study file's directory
  SourceMark config_mark;
  std::vector<std::string> sets;  ///< `set`: fixed overrides, "key.path=value", in file order
  std::vector<SourceMark> set_marks;  ///< where each is in the study
  std::vector<StudyParameter> parameters;
  StudyDesign design;
  std::optional<StudyInverse> inverse;  ///< `inverse`, if given
  std::vector<std::string> metrics;  ///< as written (`positive_work.*` not yet expanded)
  std::vector<SourceMark> metric_marks;
  SourceMark metrics_mark;  ///< the `metrics` key's value (or the root, when left out)
};

struct StudyLoad {
  std::optional<Study> study;
  Diagnostics diagnostics;
};

/// Parses and checks `text`, the contents of the study file `source`.
StudyLoad loadStudy(const std::string& text, const std::string& source);

/// Reads a study file ("-": standard input) with a config's size cap, kMaxConfigFileSize
/// (exit 4 beyond it, rather than memory filled): readTextFile's message on failure ("cannot
/// read 's.yaml': more than 16 MiB, the most a study file may have"). For exosim sweep and
/// the Python package's exodyn.sweep.
bool readStudyFile(const std::string& path, std::string* text, std::string* error);

/// One run of the study.
struct DesignPoint {
  long index = 0;                  ///< its place in the design's order, from 0
  std::string id;                  ///< runId() of its values
  std::vector<StudyValue> values;  ///< one per parameter
};

/// The design's points in design order (grid: the last parameter varying fastest; random
/// and lhs: sample order). Points whose values repeat an earlier point's (a random draw
/// among few levels) are the same run: left out, counted in `*duplicates`.
std::vector<DesignPoint> expandDesign(const Study& study, long* duplicates = nullptr);

/// The run id: FNV-1a (64 bits) of "PATH=VALUE\n" for each parameter in study order (VALUE
/// the --set text), as 16 lowercase hex digits (docs/sweep.md, "Run ids").
std::string runId(const Study& study, const std::vector<StudyValue>& values);

/// The `--set` overrides of a point: the study's `set`, then one per parameter.
std::vector<std::string> pointOverrides(const Study& study, const DesignPoint& point);

/// `--shard K/N`: the K-th (1..N) of N slices, by id.
struct Shard {
  long k = 1, n = 1;
  bool contains(const std::string& id) const;
};
std::optional<Shard> parseShard(const std::string& text, std::string* error);

/// FNV-1a, 64 bits.
std::uint64_t fnv1a(const std::string& text, std::uint64_t h = 14695981039346656037ull);

// ---- the results table (docs/sweep.md, "The results table") ------------------------------

/// The columns with their types: index:int, id:str, the parameters, status:str,
/// message:str, wall_time:f64, then the metrics (f64).
std::string tableHeader(const Study& study, const std::vector<std::string>& metric_columns);

/// One cell as CSV: as is, or quoted ("...", quotes doubled) when it holds a comma, a
/// quote or a line break (RFC 4180).
void appendCsvCell(std::string& out, const std::string& cell);

/// The first `count` cells of a CSV line (quoted cells unquoted); fewer if it has fewer.
std::vector<std::string> csvCells(const std::string& line, std::size_t count);

}  // namespace exosim
