// exosim sweep — the study against its config, one run into a row, the engine (thread pool,
// journal, resume, the final table) and --merge (sweep_run.hpp).
#include "sweep_run.hpp"

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstring>
#include <limits>
#include <map>
#include <mutex>
#include <ostream>
#include <set>
#include <sstream>
#include <thread>

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include "exit_codes.hpp"
#include "json.hpp"
#include "output_file.hpp"
#include "output_formats.hpp"
#include "run_core.hpp"

namespace exosim {

namespace {

using Kind = SweepMetric::Kind;

struct MetricName {
  const char* prefix;
  Kind kind;
  int target;  ///< 0: none, 1: an actuator, 2: a trajectory column
};
const MetricName kMetricNames[] = {
    {"W_in", Kind::WorkIn, 0},         {"D", Kind::Dissipated, 0},        {"energy_residual", Kind::EnergyResidual, 0},
    {"t_final", Kind::TFinal, 0},      {"steps", Kind::Steps, 0},         {"rhs_evals", Kind::RhsEvals, 0},
    {"positive_work", Kind::PositiveWork, 1}, {"negative_work", Kind::NegativeWork, 1}, {"peak_power", Kind::PeakPower, 1},
    {"final", Kind::Final, 2},         {"max", Kind::Max, 2},             {"min", Kind::Min, 2},
    {"peak", Kind::Peak, 2},
    {"inverse.peak", Kind::InvPeak, 3},              {"inverse.peak_speed", Kind::InvPeakSpeed, 3},
    {"inverse.peak_power", Kind::InvPeakPower, 3},   {"inverse.rms", Kind::InvRms, 3},
    {"inverse.positive_work", Kind::InvPositiveWork, 3}, {"inverse.negative_work", Kind::InvNegativeWork, 3},
    {"inverse.max_abs_residual", Kind::InvMaxResidual, 0},
    {"inverse.max_abs_generalized_force", Kind::InvMaxGeneralizedForce, 0},
};

constexpr const char* kInversePrefix = "inverse.";
bool isInverseMetric(const std::string& name) { return name.rfind(kInversePrefix, 0) == 0; }
bool isInverseKind(Kind k) { return k >= Kind::InvPeak; }

/// A metric name's entry of kMetricNames and its target ("" for none); nullptr if none fits.
const MetricName* metricOf(const std::string& m, std::string* target) {
  for (const MetricName& n : kMetricNames) {
    const std::string prefix = n.prefix;
    if (n.target == 0 && m == prefix) {
      target->clear();
      return &n;
    }
    if (n.target != 0 && m.size() > prefix.size() + 1 && m.compare(0, prefix.size() + 1, prefix + ".") == 0) {
      *target = m.substr(prefix.size() + 1);
      return &n;
    }
  }
  return nullptr;
}

/// The motion file's messages in the study's diagnostics: located in that file, sorted at the
/// study's `inverse.motion`.
void addMotionDiagnostics(Diagnostics& diag, const Diagnostics& motion, const StudyInverse& inv) {
  for (Diagnostic d : motion.sorted()) {
    d.file = inv.motion;
    d.anchor = inv.motion_mark;
    diag.items().push_back(d);
  }
}

/// The motion's messages of one run, one line ("walk.csv:3:1: message; ...").
std::string motionRefusal(const Diagnostics& motion, const std::string& file) {
  std::string out;
  for (const Diagnostic& d : motion.sorted()) out += (out.empty() ? "" : "; ") + formatDiagnostic(file, d);
  return out;
}

std::string oneLine(std::string s) {
  for (char& c : s)
    if (c == '\n' || c == '\r') c = ' ';
  return s;
}

/// The loader's messages without their positions (those are in the run's --set list, not a
/// file the user wrote): "links[0].mass: must be > 0 [kg], found -1; ...".
std::string refusal(const Diagnostics& diag) {
  std::string out;
  for (const Diagnostic& d : diag.sorted()) {
    if (!out.empty()) out += "; ";
    if (!d.file.empty()) out += d.file + ": ";
    out += (d.path.empty() ? "" : d.path + ": ") + d.message;
  }
  return oneLine(out);
}

LoadResult loadWith(const ParsedConfig& parsed, std::vector<std::string> overrides) {
  LoadOptions options;
  options.overrides = std::move(overrides);
  return loadConfig(parsed, options);
}

bool makeDirectories(const std::string& path, std::string* error) {
  std::string at;
  std::size_t pos = 0;
  while (pos != std::string::npos) {
    pos = path.find('/', pos + 1);
    at = path.substr(0, pos);
    if (at.empty()) continue;
    if (::mkdir(at.c_str(), 0777) != 0 && errno != EEXIST) {
      *error = "cannot create the directory '" + at + "': " + std::strerror(errno);
      return false;
    }
  }
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0 || !S_ISDIR(st.st_mode)) {
    *error = "cannot use '" + path + "' as the output directory: " + (errno ? std::strerror(errno) : "not a directory");
    return false;
  }
  return true;
}

/// The complete lines of `text` (each without its '\n'); a last line without one is left
/// out and its start returned in *complete_end.
std::vector<std::string> completeLines(const std::string& text, std::size_t* complete_end) {
  std::vector<std::string> out;
  std::size_t pos = 0;
  for (std::size_t nl; (nl = text.find('\n', pos)) != std::string::npos; pos = nl + 1) out.push_back(text.substr(pos, nl - pos));
  if (complete_end) *complete_end = pos;
  return out;
}

bool writeAll(int fd, const std::string& s) {
  const char* p = s.data();
  std::size_t left = s.size();
  while (left > 0) {
    const ssize_t k = ::write(fd, p, left);
    if (k < 0) {
      if (errno == EINTR) continue;
      return false;
    }
    p += k;
    left -= static_cast<std::size_t>(k);
  }
  return true;
}

/// The design index of a table row (its cells index and id), or -1 if it is not a row of
/// these points.
long rowIndex(const std::string& line, const std::vector<DesignPoint>& points) {
  const std::vector<std::string> cells = csvCells(line, 2);
  char* tail = nullptr;
  const long index = cells.size() == 2 ? std::strtol(cells[0].c_str(), &tail, 10) : -1;
  if (index < 0 || index >= static_cast<long>(points.size()) || (tail && *tail) ||
      points[static_cast<std::size_t>(index)].id != cells[1])
    return -1;
  return index;
}

/// DIR/results.csv: the header, then the rows in design order, written atomically.
bool writeTable(const std::string& dir, const std::string& header, const std::map<long, std::string>& rows,
                std::string* path, std::string* error) {
  OutputFile table;
  *path = dir + "/results.csv";
  if (!table.open(*path, error)) return false;
  table.write(header + "\n");
  for (const auto& entry : rows) table.write(entry.second);
  return table.commit(error);
}

}  // namespace

std::optional<SweepRunner> SweepRunner::make(const Study& study, Diagnostics& diag, int* exit_code) {
  SweepRunner r;
  r.study_ = study;
  std::string error;
  if (!readTextFile(study.config, &r.text_, &error)) {
    diag.error(study.config_mark, "config", error);
    *exit_code = kExitIo;
    return std::nullopt;
  }
  *exit_code = kExitUsage;
  r.parsed_.emplace(r.text_, study.config);  // parsed once, loaded per run with its overrides
  const std::size_t before = diag.size();
  // The base config with the study's fixed values: its messages at the study's place.
  LoadResult base = loadWith(*r.parsed_, study.sets);
  if (!base.ok()) {
    for (const Diagnostic& d : base.diagnostics.sorted()) {
      const int k = d.mark.origin;
      const SourceMark at = k > 0 && static_cast<std::size_t>(k) <= study.set_marks.size()
                                ? study.set_marks[static_cast<std::size_t>(k) - 1]
                                : study.config_mark;
      Diagnostic copy = d;
      if (k > 0) copy.mark = SourceMark{};
      diag.error(at, k > 0 ? "set" : "config", "the base config: " + formatDiagnostic(study.config, copy));
    }
    return std::nullopt;
  }
  r.forward_ = std::any_of(study.metrics.begin(), study.metrics.end(), [](const std::string& m) { return !isInverseMetric(m); });
  r.inverse_ = study.inverse.has_value();
  std::ostringstream settings;
  if (r.forward_ && !checkRunSettings(*base.config, settings)) {
    std::string text = settings.str();
    while (!text.empty() && text.back() == '\n') text.pop_back();
    diag.error(study.config_mark, "config", "the base config cannot be run: " + oneLine(text));
    return std::nullopt;
  }
  // Each parameter at its first value: a key path that does not fit the config is the study's error.
  for (std::size_t j = 0; j < study.parameters.size(); ++j) {
    const StudyParameter& p = study.parameters[j];
    const StudyValue v = p.levels.empty() ? p.quantile(0.5) : p.levels[0];
    std::vector<std::string> sets = study.sets;
    sets.push_back(p.path + "=" + v.text);
    const LoadResult one = loadWith(*r.parsed_, sets);
    if (!one.ok())
      diag.error(p.mark, KeyPath().key("parameters").index(j),
                 "with " + p.path + " = " + v.text + " (its " + (p.levels.empty() ? "median" : "first value") +
                     ") the config is refused: " + refusal(one.diagnostics));
  }
  if (diag.size() > before) return std::nullopt;

  // The motion, read and parsed once, and checked against the base config (its messages
  // located in it): the inverse dynamics' actuators.
  std::vector<std::string> inverse_actuators;
  if (r.inverse_) {
    const StudyInverse& inv = *study.inverse;
    if (!readTextFile(inv.motion, &r.motion_text_, &error)) {
      diag.error(inv.motion_mark, "inverse.motion", error);
      *exit_code = kExitIo;
      return std::nullopt;
    }
    Diagnostics md(inv.motion);
    MotionTable table;
    PreparedMotion prepared;
    if (!parseMotion(r.motion_text_, &table, &md) || !prepareMotion(*base.config, table, inv.settings, &prepared, &md)) {
      addMotionDiagnostics(diag, md, inv);
      return std::nullopt;
    }
    inverse_actuators = inverseDynamicsOf(*base.config, prepared).actuators;
    r.motion_ = std::move(table);
  }

  // The metrics, against the base config's columns and actuators.
  exodyn::sim::Simulator sim = makeSimulator(*base.config);
  std::vector<std::string> columns = trajectoryColumns(sim.system());
  columns.erase(columns.begin());  // t
  std::vector<std::string> actuators;
  for (const exodyn::sim::Actuator& a : sim.system().actuators()) actuators.push_back(a.name);
  auto poolOf = [&](int target) -> const std::vector<std::string>& {
    return target == 1 ? actuators : target == 2 ? columns : inverse_actuators;
  };
  std::vector<std::string> known;
  for (const MetricName& m : kMetricNames) {
    if (isInverseMetric(m.prefix) && !r.inverse_) continue;
    if (m.target == 0) known.push_back(m.prefix);
    if (m.target == 0) continue;
    for (const std::string& t : poolOf(m.target)) known.push_back(std::string(m.prefix) + "." + t);
    known.push_back(std::string(m.prefix) + ".*");
  }
  std::set<std::string> names;
  for (const StudyParameter& p : study.parameters) names.insert(p.name);
  for (std::size_t k = 0; k < study.metrics.size(); ++k) {
    const std::string& m = study.metrics[k];
    const SourceMark at = k < study.metric_marks.size() ? study.metric_marks[k] : study.metrics_mark;
    const KeyPath path = k < study.metric_marks.size() ? KeyPath().key("metrics").index(k) : KeyPath().key("metrics");
    if (isInverseMetric(m) && !r.inverse_) {
      diag.error(at, path, "the metric '" + m + "' is of the inverse dynamics: the study needs its inverse: {motion: FILE}");
      continue;
    }
    std::string target;
    const MetricName* spec = metricOf(m, &target);
    const std::string prefix = spec ? spec->prefix : "";
    std::vector<std::string> targets;
    if (spec && spec->target == 0) targets.push_back("");
    if (spec && spec->target != 0) {
      const std::vector<std::string>& pool = poolOf(spec->target);
      if (target == "*") targets = pool;
      else if (std::find(pool.begin(), pool.end(), target) != pool.end()) targets.push_back(target);
      else spec = nullptr;
    }
    if (!spec) {
      std::string msg = "unknown metric '" + m + "'";
      const std::string guess = didYouMean(m, known);
      msg += guess.empty() ? " (docs/sweep.md, \"Metrics\": W_in, D, energy_residual, positive_work.ACTUATOR, final.COLUMN, ...)"
                           : "; did you mean '" + guess + "'?";
      diag.error(at, path, msg);
      continue;
    }
    for (const std::string& t : targets) {
      const std::string column = t.empty() ? prefix : prefix + "." + t;
      if (!names.insert(column).second) {
        diag.error(at, path, "the column '" + column + "' is already in the table (a parameter or an earlier metric)");
        continue;
      }
      r.metrics_.push_back(SweepMetric{spec->kind, column, t});
    }
  }
  if (diag.size() > before) return std::nullopt;
  std::vector<std::string> metric_columns;
  for (const SweepMetric& m : r.metrics_) metric_columns.push_back(m.column);
  r.header_ = tableHeader(study, metric_columns);
  *exit_code = kExitOk;
  return r;
}

std::string SweepRunner::fingerprint(const std::vector<DesignPoint>& points) const {
  std::uint64_t h = fnv1a(header_ + "\n" + study_.config + "\n" + text_ + "\n");
  for (const std::string& s : study_.sets) h = fnv1a(s + "\n", h);
  if (study_.inverse) {  // the motion and how it is read
    const InverseSettings& st = study_.inverse->settings;
    h = fnv1a(study_.inverse->motion + "\n" + motion_text_ + "\n" + st.angles + "," + st.coordinates + "," +
                  shortestDecimal(st.filter_hz) + "," + std::to_string(st.filter_order) + "," + std::to_string(st.stencil) + "\n",
              h);
    for (const std::string& m : st.maps) h = fnv1a(m + "\n", h);
  }
  for (const DesignPoint& p : points) h = fnv1a(p.id + "\n", h);
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

std::optional<Config> SweepRunner::config(const DesignPoint& point, Diagnostics& diag) const {
  LoadResult loaded = loadWith(*parsed_, pointOverrides(study_, point));
  if (!loaded.ok()) {
    diag = loaded.diagnostics;
    return std::nullopt;
  }
  return std::move(loaded.config);
}

SweepOutcome SweepRunner::run(const DesignPoint& point, const volatile std::sig_atomic_t* stop,
                              const std::string& trajectory) const {
  using Clock = std::chrono::steady_clock;
  const auto start = Clock::now();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  SweepOutcome out;
  out.metrics.assign(metrics_.size(), nan);
  auto finish = [&]() {
    out.wall_time = std::chrono::duration<double>(Clock::now() - start).count();
    return out;
  };
  try {
    LoadResult loaded = loadWith(*parsed_, pointOverrides(study_, point));
    if (!loaded.ok()) {
      out.status = "invalid";
      out.message = refusal(loaded.diagnostics);
      return finish();
    }
    const Config& cfg = *loaded.config;
    if (inverse_ && !runInverse(cfg, trajectory, out)) return finish();
    if (!forward_) {
      out.status = "completed";
      return finish();
    }
    exodyn::sim::Simulator sim = makeSimulator(cfg, stop);
    const std::vector<std::string> columns = trajectoryColumns(sim.system());
    std::vector<std::string> actuators;
    for (const exodyn::sim::Actuator& a : sim.system().actuators()) actuators.push_back(a.name);
    // Where each metric's value is in this run's rows (-1: this run has no such column).
    std::vector<int> at(metrics_.size(), -1);
    std::vector<double> acc(metrics_.size(), nan);
    for (std::size_t k = 0; k < metrics_.size(); ++k) {
      const SweepMetric& m = metrics_[k];
      if (isInverseKind(m.kind)) continue;
      const std::vector<std::string>& pool = m.kind == Kind::PeakPower ? actuators : columns;
      const auto it = std::find(pool.begin(), pool.end(), m.target);
      if (!m.target.empty() && it != pool.end()) at[k] = static_cast<int>(it - pool.begin());
      if (m.kind == Kind::Max) acc[k] = -std::numeric_limits<double>::infinity();
      if (m.kind == Kind::Min) acc[k] = std::numeric_limits<double>::infinity();
      if (m.kind == Kind::Peak || m.kind == Kind::PeakPower) acc[k] = 0.0;
    }
    std::vector<double> last;
    const bool want_last = std::any_of(metrics_.begin(), metrics_.end(), [](const SweepMetric& m) { return m.kind == Kind::Final; });
    OutputFile file;
    std::unique_ptr<TrajectoryWriter> writer;
    std::string text, error;
    if (!trajectory.empty()) {
      if (!file.open(trajectory, &error)) throw std::runtime_error(error);
      writer = makeTrajectoryWriter(OutputFormat::Csv, columns);
      writer->begin(text);
      file.write(text);
      text.clear();
    }
    const exodyn::sim::SimulationResult res = simulateRows(sim, cfg.q, cfg.qd, [&](const std::vector<double>& v, double) {
      const auto& power = sim.system().actuatorPowers();
      for (std::size_t k = 0; k < metrics_.size(); ++k) {
        if (at[k] < 0) continue;
        const Kind kind = metrics_[k].kind;
        if (kind == Kind::PeakPower) {
          acc[k] = std::max(acc[k], std::abs(power[at[k]]));
          continue;
        }
        const double x = v[static_cast<std::size_t>(at[k])];
        if (kind == Kind::Max) acc[k] = std::max(acc[k], x);
        else if (kind == Kind::Min) acc[k] = std::min(acc[k], x);
        else if (kind == Kind::Peak) acc[k] = std::max(acc[k], std::abs(x));
      }
      if (want_last) last.assign(v.begin(), v.end());
      if (writer) {
        writer->row(v.data(), text);
        file.write(text);
        text.clear();
      }
      return true;
    });
    if (writer && !file.commit(&error)) throw std::runtime_error(error);
    out.status = res.status == exodyn::sim::SimulationStatus::Stopped ? "stopped" : statusName(res.status);
    out.message = oneLine(res.message);
    if (res.status != exodyn::sim::SimulationStatus::Completed) return finish();
    for (std::size_t k = 0; k < metrics_.size(); ++k) {
      const SweepMetric& m = metrics_[k];
      double& v = out.metrics[k];
      if (isInverseKind(m.kind)) continue;  // runInverse's
      switch (m.kind) {
        case Kind::WorkIn: v = res.work_in; break;
        case Kind::Dissipated: v = res.dissipated; break;
        case Kind::EnergyResidual: v = res.max_energy_residual; break;
        case Kind::TFinal: v = res.t_final; break;
        case Kind::Steps: v = static_cast<double>(res.stats.steps); break;
        case Kind::RhsEvals: v = static_cast<double>(res.stats.rhs_evals); break;
        case Kind::PositiveWork:
        case Kind::NegativeWork:
          for (const exodyn::sim::ActuatorWork& w : res.work)
            if (w.name == m.target) v = m.kind == Kind::PositiveWork ? w.positive : w.negative;
          break;
        case Kind::Final:
          if (at[k] >= 0 && !last.empty()) v = last[static_cast<std::size_t>(at[k])];
          break;
        case Kind::Max:
        case Kind::Min:
        case Kind::Peak:
        case Kind::PeakPower:
          if (at[k] >= 0) v = acc[k];
          break;
        default: break;
      }
    }
  } catch (const std::exception& e) {
    out.status = "error";
    out.message = oneLine(e.what());
  }
  return finish();
}

bool SweepRunner::runInverse(const Config& cfg, const std::string& trajectory, SweepOutcome& out) const {
  const StudyInverse& inv = *study_.inverse;
  Diagnostics md(inv.motion);
  PreparedMotion motion;
  if (!prepareMotion(cfg, *motion_, inv.settings, &motion, &md)) {
    out.status = "invalid";
    out.message = oneLine(motionRefusal(md, inv.motion));
    return false;
  }
  const InverseResult r = inverseDynamicsOf(cfg, motion);
  if (!trajectory.empty()) {
    const std::string path = trajectory.substr(0, trajectory.size() - 4) + ".inverse.csv";  // ID.csv
    OutputFile file;
    std::string error;
    if (!file.open(path, &error)) throw std::runtime_error(error);
    file.write(inverseRowsText(r, OutputFormat::Csv));
    if (!file.commit(&error)) throw std::runtime_error(error);
  }
  // inverse_core's figures of each actuator over the whole motion (the summary's).
  const Eigen::Index ns = motion.t.size();
  std::vector<std::optional<ActuatorSizing>> sizing(r.actuators.size());
  for (std::size_t k = 0; k < metrics_.size(); ++k) {
    const SweepMetric& m = metrics_[k];
    if (!isInverseKind(m.kind)) continue;
    double& v = out.metrics[k];
    if (m.kind == Kind::InvMaxResidual) v = maxAbs(r.residual);
    if (m.kind == Kind::InvMaxGeneralizedForce) v = maxAbs(r.Q);
    const auto it = std::find(r.actuators.begin(), r.actuators.end(), m.target);
    if (m.target.empty() || it == r.actuators.end()) continue;
    const std::size_t a = static_cast<std::size_t>(it - r.actuators.begin());
    if (!sizing[a]) sizing[a] = actuatorSizing(motion.t, r, static_cast<int>(a), 0, ns - 1);
    const ActuatorSizing& z = *sizing[a];
    switch (m.kind) {
      case Kind::InvPeak: v = z.peak; break;
      case Kind::InvPeakSpeed: v = z.peak_speed; break;
      case Kind::InvPeakPower: v = z.peak_power; break;
      case Kind::InvRms: v = z.rms; break;
      case Kind::InvPositiveWork: v = z.positive_work; break;
      case Kind::InvNegativeWork: v = z.negative_work; break;
      default: break;
    }
  }
  return true;
}

std::string SweepRunner::row(const DesignPoint& point, const SweepOutcome& o) const {
  std::string s = std::to_string(point.index) + "," + point.id;
  for (const StudyValue& v : point.values) {
    s += ',';
    appendCsvCell(s, v.cell);
  }
  s += ',' + o.status + ',';
  appendCsvCell(s, o.message);
  s += ',';
  appendShortestDecimal(s, o.wall_time);
  for (double v : o.metrics) {
    s += ',';
    if (!std::isnan(v)) appendShortestDecimal(s, v);
  }
  return s + '\n';
}

// ---- the engine ----------------------------------------------------------------------------

namespace {

/// DIR/journal.csv: "# exosim sweep journal FINGERPRINT", the header, then one row per
/// recorded run in the order they finished (docs/sweep.md, "The output directory").
class Journal {
 public:
  ~Journal() {
    if (fd_ >= 0) ::close(fd_);
  }
  /// Opens (creating, or with `resume` reading) the journal; the rows it holds by index.
  int open(const std::string& path, const std::string& first, const std::string& header,
           const std::vector<DesignPoint>& points, bool resume, std::map<long, std::string>* rows, std::string* error) {
    path_ = path;
    fd_ = ::open(path.c_str(), O_RDWR | O_CREAT | O_APPEND | O_CLOEXEC, 0666);
    if (fd_ < 0) {
      *error = "cannot write '" + path + "': " + std::strerror(errno);
      return kExitIo;
    }
    if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
      *error = "'" + path + "' is in use by another exosim sweep";
      return kExitUsage;
    }
    std::string text;
    if (!readTextFile(path, &text, error)) return kExitIo;
    if (text.empty()) return writeAll(fd_, first + "\n" + header + "\n") ? kExitOk : ioError(error);
    std::size_t end = 0;
    const std::vector<std::string> lines = completeLines(text, &end);
    const std::string dir = path.substr(0, path.rfind('/') + 1);
    if (!resume) {
      *error = "'" + dir + "' already holds a study's runs (journal.csv): --resume continues it; or choose another -o";
      return kExitUsage;
    }
    if (lines.size() < 2 || lines[0] != first || lines[1] != header) {
      *error = "'" + path + "' is the journal of another study (or another version of it): choose another -o";
      return kExitUsage;
    }
    for (std::size_t k = 2; k < lines.size(); ++k) {
      const long index = rowIndex(lines[k], points);
      if (index < 0) {
        *error = path + ":" + std::to_string(k + 1) + ": not a row of this study";
        return kExitUsage;
      }
      rows->emplace(index, lines[k] + "\n");  // a repeat (two sweeps at once, once) keeps the first
    }
    // A row torn by a kill is dropped; the run is done again.
    if (end < text.size() && ::ftruncate(fd_, static_cast<off_t>(end)) != 0) return ioError(error);
    return kExitOk;
  }
  bool append(const std::string& row) { return writeAll(fd_, row); }
  int ioError(std::string* error) const {
    *error = "cannot write '" + path_ + "': " + std::strerror(errno);
    return kExitIo;
  }

 private:
  std::string path_;
  int fd_ = -1;
};

}  // namespace

SweepResult runSweep(const SweepRunner& runner, const std::vector<DesignPoint>& points, const SweepOptions& options) {
  SweepResult out;
  std::string dir = options.dir;
  while (dir.size() > 1 && dir.back() == '/') dir.pop_back();
  if (!makeDirectories(dir, &out.error)) {
    out.exit_code = kExitIo;
    return out;
  }
  const std::string runs_dir = dir + "/runs";
  if (options.save_trajectories && !makeDirectories(runs_dir, &out.error)) {
    out.exit_code = kExitIo;
    return out;
  }
  Journal journal;
  std::map<long, std::string> rows;
  out.exit_code = journal.open(dir + "/journal.csv", "# exosim sweep journal " + runner.fingerprint(points),
                               runner.header(), points, options.resume, &rows, &out.error);
  if (out.exit_code != kExitOk) return out;

  std::vector<const DesignPoint*> pending;
  for (const DesignPoint& p : points) {
    if (!options.shard.contains(p.id)) continue;
    if (rows.count(p.index)) ++out.progress.skipped;
    else pending.push_back(&p);
  }
  out.progress.total = static_cast<long>(pending.size());
  std::mutex mutex;
  if (options.progress) options.progress(out.progress);
  std::atomic<std::size_t> next{0};
  bool io_failed = false;
  auto stopping = [&]() {
    return (options.drain && *options.drain) || (options.abort && *options.abort);
  };
  auto work = [&]() {
    for (std::size_t k; !stopping() && (k = next.fetch_add(1)) < pending.size();) {
      const DesignPoint& p = *pending[k];
      const SweepOutcome o = runner.run(p, options.abort, options.save_trajectories ? runs_dir + "/" + p.id + ".csv" : "");
      if (!o.recorded()) continue;
      std::string text = runner.row(p, o);
      std::lock_guard<std::mutex> lock(mutex);
      if (io_failed) return;
      if (!journal.append(text)) {
        io_failed = true;
        journal.ioError(&out.error);
        return;
      }
      rows.emplace(p.index, std::move(text));
      ++out.progress.done;
      if (o.status != "completed") ++out.progress.failed;
      if (options.progress) options.progress(out.progress);
    }
  };
  unsigned threads = options.threads > 0 ? static_cast<unsigned>(options.threads)
                                         : std::max(1u, std::thread::hardware_concurrency());
  threads = static_cast<unsigned>(std::min<std::size_t>(threads, std::max<std::size_t>(1, pending.size())));
  {
    std::vector<std::thread> pool;
    for (unsigned t = 1; t < threads; ++t) pool.emplace_back(work);
    work();
    for (std::thread& t : pool) t.join();
  }
  out.interrupted = out.progress.done < out.progress.total;
  if (io_failed) {
    out.exit_code = kExitIo;
    return out;
  }
  // The table: every recorded row, in design order.
  if (!writeTable(dir, runner.header(), rows, &out.table, &out.error)) out.exit_code = kExitIo;
  return out;
}

int mergeSweep(const SweepRunner& runner, const std::vector<DesignPoint>& points, const std::vector<std::string>& dirs,
               const std::string& output, std::vector<std::string>* missing, std::ostream& err) {
  std::map<long, std::string> rows;
  std::map<long, std::string> where;
  bool bad = false;
  for (const std::string& d : dirs) {
    const std::string path = d + (d.empty() || d.back() == '/' ? "" : "/") + "results.csv";
    std::string text, error;
    if (!readTextFile(path, &text, &error)) {
      err << "exosim: " << error << '\n';
      return kExitIo;
    }
    const std::vector<std::string> lines = completeLines(text, nullptr);
    if (lines.empty() || lines[0] != runner.header()) {
      err << "exosim: " << path << ":1: not a table of this study (its header differs)\n";
      bad = true;
      continue;
    }
    for (std::size_t k = 1; k < lines.size(); ++k) {
      const long index = rowIndex(lines[k], points);
      if (index < 0) {
        err << "exosim: " << path << ":" << k + 1 << ": not a row of this study\n";
        bad = true;
        continue;
      }
      const auto seen = where.find(index);
      if (seen != where.end()) {
        err << "exosim: " << path << ":" << k + 1 << ": run " << points[static_cast<std::size_t>(index)].id
            << " is also in " << seen->second
            << ": the shards overlap\n";
        bad = true;
        continue;
      }
      where.emplace(index, path);
      rows.emplace(index, lines[k] + "\n");
    }
  }
  if (bad) return kExitUsage;
  for (const DesignPoint& p : points)
    if (!rows.count(p.index)) missing->push_back(p.id);
  std::string dir = output, error;
  while (dir.size() > 1 && dir.back() == '/') dir.pop_back();
  if (!makeDirectories(dir, &error)) {
    err << "exosim: " << error << '\n';
    return kExitIo;
  }
  std::string path;
  if (!writeTable(dir, runner.header(), rows, &path, &error)) {
    err << "exosim: " << error << '\n';
    return kExitIo;
  }
  return kExitOk;
}

}  // namespace exosim
