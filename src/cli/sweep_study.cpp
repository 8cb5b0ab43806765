// exosim sweep — the study file, its designs and ids, the table's text (sweep_study.hpp).
#include "sweep_study.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <set>
#include <unordered_set>

#include "config.hpp"
#include "json.hpp"
#include "key_path.hpp"
#include "schema.hpp"

namespace exosim {

namespace {

// ---- the key tables of a study (docs/sweep.md, "The study file") -------------------------

const KeyTable& studyKeys() {
  static const KeyTable t = {
      {"config", Need::Required, "", "the base config, relative to the study file"},
      {"set", Need::Optional, "", "fixed overrides of every run, key path: value"},
      {"parameters", Need::Required, "", "the list of parameters, each a key path and its values"},
      {"design", Need::Optional, "", "grid (default), random or lhs"},
      {"inverse", Need::Optional, "", "each run's inverse dynamics of a motion: {motion: FILE, ...}"},
      {"metrics", Need::Optional, "", "the results of each run to tabulate"},
  };
  return t;
}
const KeyTable& inverseKeys() {
  static const KeyTable t = {
      {"motion", Need::Required, "", "the motion file, relative to the study file (as exosim inverse --motion)"},
      {"map", Need::Optional, "", "a list of TARGET=COLUMN or TARGET=-COLUMN (as --map)"},
      {"angles", Need::Optional, "", "rad or deg (as --angles)"},
      {"coordinates", Need::Optional, "", "absolute or joint (as --coordinates)"},
      {"filter_hz", Need::Optional, "", "the low-pass cutoff [Hz] (as --filter-hz)"},
      {"filter_order", Need::Optional, "", "the filter's order (as --filter-order)"},
      {"stencil", Need::Optional, "", "samples of the differentiation stencil (as --stencil)"},
  };
  return t;
}
const KeyTable& parameterKeys() {
  static const KeyTable t = {
      {"path", Need::Required, "", "the key path that the parameter sets, as --set takes it"},
      {"name", Need::Optional, "", "its column in the table (default: the path)"},
      {"values", Need::Optional, "", "a list of values"},
      {"range", Need::Optional, "", "{from, to, steps, scale}"},
      {"distribution", Need::Optional, "", "{type, low, high | mean, sd}"},
  };
  return t;
}
const KeyTable& rangeKeys() {
  static const KeyTable t = {
      {"from", Need::Required, "", "the first value"},
      {"to", Need::Required, "", "the last value"},
      {"steps", Need::Optional, "", "the number of values, the ends included"},
      {"scale", Need::Optional, "", "linear (default) or log"},
  };
  return t;
}
const KeyTable& distributionKeys() {
  static const KeyTable t = {
      {"type", Need::Required, "", "uniform, log-uniform or normal"},
      {"low", Need::Optional, "", "the lower bound (uniform, log-uniform)"},
      {"high", Need::Optional, "", "the upper bound (uniform, log-uniform)"},
      {"mean", Need::Optional, "", "the mean (normal)"},
      {"sd", Need::Optional, "", "the standard deviation (normal)"},
  };
  return t;
}
const KeyTable& designKeys() {
  static const KeyTable t = {
      {"type", Need::Required, "", "grid, random or lhs"},
      {"samples", Need::Optional, "", "the number of runs (random, lhs)"},
      {"seed", Need::Optional, "", "the seed of the random numbers (random, lhs; default 0)"},
  };
  return t;
}

/// The most design points a study may have (memory: a few hundred bytes each).
constexpr long kMaxPoints = 10'000'000;

const char* const kFixedColumns[] = {"index", "id", "status", "message", "wall_time"};

std::string directoryOf(const std::string& path) {
  const std::size_t slash = path.rfind('/');
  if (slash == std::string::npos) return "";
  return slash == 0 ? "/" : path.substr(0, slash + 1);
}

/// A YAML value as the text of a --set VALUE that reads back as the same value.
std::string valueText(const YAML::Node& node) {
  if (node.IsScalar()) {
    double v = 0.0;
    if (isPlainScalar(node) && parseNumber(node.Scalar(), &v) == NumberParse::Ok) return shortestDecimal(v);
    if (node.Tag() == "!") return JsonWriter::string(node.Scalar());  // quoted: stays a string
    return node.Scalar();
  }
  YAML::Emitter e;
  e.SetMapFormat(YAML::Flow);
  e.SetSeqFormat(YAML::Flow);
  e << node;
  return e.c_str();
}

/// Acklam's rational approximation of the standard normal quantile, refined by one step of
/// Halley's method on erfc (relative error below 1e-15).
double normalQuantile(double p) {
  static const double a[] = {-3.969683028665376e+01, 2.209460984245205e+02, -2.759285104469687e+02,
                             1.383577518672690e+02,  -3.066479806614716e+01, 2.506628277459239e+00};
  static const double b[] = {-5.447609879822406e+01, 1.615858368580409e+02, -1.556989798598866e+02,
                             6.680131188771972e+01,  -1.328068155288572e+01};
  static const double c[] = {-7.784894002430293e-03, -3.223964580411365e-01, -2.400758277161838e+00,
                             -2.549732539343734e+00, 4.374664141464968e+00,  2.938163982698783e+00};
  static const double d[] = {7.784695709041462e-03, 3.224671290700398e-01, 2.445134137142996e+00,
                             3.754408661907416e+00};
  const double plow = 0.02425;
  double x;
  if (p < plow) {
    const double q = std::sqrt(-2 * std::log(p));
    x = (((((c[0] * q + c[1]) * q + c[2]) * q + c[3]) * q + c[4]) * q + c[5]) /
        ((((d[0] * q + d[1]) * q + d[2]) * q + d[3]) * q + 1);
  } else if (p <= 1 - plow) {
    const double q = p - 0.5, r = q * q;
    x = (((((a[0] * r + a[1]) * r + a[2]) * r + a[3]) * r + a[4]) * r + a[5]) * q /
        (((((b[0] * r + b[1]) * r + b[2]) * r + b[3]) * r + b[4]) * r + 1);
  } else {
    const double q = std::sqrt(-2 * std::log(1 - p));
    x = -(((((c[0] * q + c[1]) * q + c[2]) * q + c[3]) * q + c[4]) * q + c[5]) /
        ((((d[0] * q + d[1]) * q + d[2]) * q + d[3]) * q + 1);
  }
  const double e = 0.5 * std::erfc(-x / std::sqrt(2.0)) - p;
  const double u = e * std::sqrt(2 * 3.14159265358979323846) * std::exp(x * x / 2);
  return x - u / (1 + x * u / 2);
}

StudyValue numberValue(double v) {
  const std::string t = shortestDecimal(v);
  return StudyValue{t, v, true, t};
}

/// Uniform on (0, 1) from 53 random bits: ((x >> 11) + 0.5) / 2^53 (never 0 or 1).
double unit(std::mt19937_64& rng) { return (static_cast<double>(rng() >> 11) + 0.5) * 0x1p-53; }

class StudyReader {
 public:
  StudyReader(Study& s, Diagnostics& diag) : s_(s), ctx_{diag, marks_} {}

  void run(const YAML::Node& doc) {
    MapReader root(ctx_, doc, KeyPath(), studyKeys(), "a map of study keys (config, parameters, design, metrics)",
                   {1, 1});
    if (!root.ok()) return;
    if (root.has("config")) {
      const auto t = readText(ctx_, root.value("config"), root.path("config"), root.valueMark("config"),
                              "the file name of the base config");
      s_.config_mark = root.valueMark("config");
      if (t) {
        if (t->empty()) ctx_.diag.error(s_.config_mark, root.path("config"), "expected a file name, found ''");
        s_.config = (!t->empty() && (*t)[0] == '/') ? *t : directoryOf(s_.source) + *t;
      }
    }
    if (root.has("set")) readSets(root.value("set"), root.path("set"), root.valueMark("set"));
    if (root.has("design")) readDesign(root.value("design"), root.path("design"), root.valueMark("design"));
    if (root.has("parameters"))
      readParameters(root.value("parameters"), root.path("parameters"), root.valueMark("parameters"));
    if (root.has("inverse")) readInverse(root.value("inverse"), root.path("inverse"), root.valueMark("inverse"));
    s_.metrics_mark = root.has("metrics") ? root.valueMark("metrics") : root.mark();
    if (root.has("metrics")) readMetrics(root.value("metrics"), root.path("metrics"));
    else if (root.has("inverse"))
      s_.metrics = {"inverse.peak.*", "inverse.peak_power.*", "inverse.positive_work.*", "inverse.negative_work.*"};
    else s_.metrics = {"W_in", "D", "energy_residual", "positive_work.*", "negative_work.*"};
  }

 private:
  void readInverse(const YAML::Node& node, const KeyPath& path, SourceMark mark) {
    MapReader r(ctx_, node, path, inverseKeys(), "a map {motion: FILE, map, angles, coordinates, filter_hz, ...}", mark);
    if (!r.ok()) return;
    StudyInverse inv;
    inv.mark = mark;
    InverseSettings& st = inv.settings;
    const std::size_t before = ctx_.diag.size();
    if (r.has("motion")) {
      inv.motion_mark = r.valueMark("motion");
      const auto t = readText(ctx_, r.value("motion"), r.path("motion"), inv.motion_mark, "the file name of the motion");
      if (t && t->empty()) ctx_.diag.error(inv.motion_mark, r.path("motion"), "expected a file name, found ''");
      if (t && !t->empty()) inv.motion = (*t)[0] == '/' ? *t : directoryOf(s_.source) + *t;
    }
    if (r.has("map")) {
      const YAML::Node m = r.value("map");
      if (!m.IsSequence()) {
        ctx_.diag.error(r.valueMark("map"), r.path("map"), "expected a list such as [theta1_2=-knee_angle_r], found " + describe(m));
      } else {
        for (std::size_t k = 0; k < m.size(); ++k) {
          const SourceMark at = markOf(m[k]).known() ? markOf(m[k]) : r.valueMark("map");
          if (const auto t = readText(ctx_, m[k], r.path("map").index(k), at, "TARGET=COLUMN")) st.maps.push_back(*t);
        }
      }
    }
    if (r.has("angles"))
      if (const auto c = readChoice(ctx_, r.value("angles"), r.path("angles"), r.valueMark("angles"), {"rad", "deg"}))
        st.angles = *c;
    if (r.has("coordinates"))
      if (const auto c = readChoice(ctx_, r.value("coordinates"), r.path("coordinates"), r.valueMark("coordinates"),
                                    {"absolute", "joint"}))
        st.coordinates = *c;
    if (r.has("filter_hz")) {
      if (const auto v = readFiniteNumber(ctx_, r, "filter_hz", "[Hz]")) {
        if (*v > 0) st.filter_hz = *v;
        else ctx_.diag.error(r.valueMark("filter_hz"), r.path("filter_hz"), "must be > 0 [Hz], found " + shortestDecimal(*v));
      }
    }
    for (const char* key : {"filter_order", "stencil"})
      if (r.has(key))
        if (const auto n = readInteger(ctx_, r.value(key), r.path(key), r.valueMark(key)))
          (std::string(key) == "stencil" ? st.stencil : st.filter_order) = static_cast<int>(std::max(-1000000L, std::min(*n, 1000000L)));
    std::string option;
    if (const std::string why = inverseSettingsError(st, &option); !why.empty()) {
      std::string key = option;
      std::replace(key.begin(), key.end(), '-', '_');
      ctx_.diag.error(r.has(key) ? r.valueMark(key) : mark, r.path(key), why);
    }
    if (ctx_.diag.size() == before) s_.inverse = std::move(inv);
  }
  void readSets(const YAML::Node& node, const KeyPath& path, SourceMark mark) {
    if (!node.IsMap()) {
      ctx_.diag.error(mark, path, "expected a map of key paths to values, found " + describe(node));
      return;
    }
    for (auto it = node.begin(); it != node.end(); ++it) {
      const YAML::Node k = it->first, v = it->second;
      std::string why;
      const std::optional<KeyPath> kp = k.IsScalar() ? KeyPath::parse(k.Scalar(), &why) : std::nullopt;
      if (!kp || kp->isRoot()) {
        ctx_.diag.error(markOf(k), path, k.IsScalar() ? "bad key path '" + k.Scalar() + "': " + (why.empty() ? "the root" : why)
                                                      : "expected a key path, found " + describe(k));
        continue;
      }
      if (!v.IsDefined() || v.IsNull()) {
        ctx_.diag.error(markOf(k), path.key(k.Scalar()), "expected a value, found nothing (null)");
        continue;
      }
      s_.sets.push_back(kp->str() + "=" + valueText(v));
      s_.set_marks.push_back(markOf(k));
      set_paths_.push_back(kp->str());
    }
  }

  void readDesign(const YAML::Node& node, const KeyPath& path, SourceMark mark) {
    static const std::vector<std::string> kinds = {"grid", "random", "lhs"};
    if (node.IsScalar()) {
      const auto c = readChoice(ctx_, node, path, mark, kinds);
      if (c && *c != "grid")
        ctx_.diag.error(mark, path, "a " + *c + " design needs its sample count: {type: " + *c + ", samples: N, seed: S}");
      return;
    }
    MapReader d(ctx_, node, path, designKeys(), "grid, or a map {type: random|lhs, samples, seed}", mark);
    if (!d.ok() || !d.has("type")) return;
    const auto c = readChoice(ctx_, d.value("type"), d.path("type"), d.valueMark("type"), kinds);
    if (!c) return;
    s_.design.type = *c == "grid" ? DesignType::Grid : *c == "random" ? DesignType::Random : DesignType::Lhs;
    if (s_.design.type == DesignType::Grid) {
      for (const char* k : {"samples", "seed"})
        if (d.has(k)) ctx_.diag.error(d.keyMark(k), d.path(k), std::string("a grid has no ") + k + ": every combination is run");
      return;
    }
    if (!d.has("samples")) {
      ctx_.diag.error(d.mark(), d.path("samples"), "missing required key 'samples' (the number of runs of a " + *c + " design)");
    } else if (const auto n = readInteger(ctx_, d.value("samples"), d.path("samples"), d.valueMark("samples"))) {
      if (*n < 1 || *n > kMaxPoints)
        ctx_.diag.error(d.valueMark("samples"), d.path("samples"),
                        "must be 1.." + std::to_string(kMaxPoints) + ", found " + std::to_string(*n));
      else
        s_.design.samples = *n;
    }
    if (d.has("seed")) {
      if (const auto n = readInteger(ctx_, d.value("seed"), d.path("seed"), d.valueMark("seed"))) {
        if (*n < 0) ctx_.diag.error(d.valueMark("seed"), d.path("seed"), "must be >= 0, found " + std::to_string(*n));
        else s_.design.seed = static_cast<std::uint64_t>(*n);
      }
    }
  }

  void readParameters(const YAML::Node& node, const KeyPath& path, SourceMark mark) {
    if (!node.IsSequence() || node.size() == 0) {
      ctx_.diag.error(mark, path, "expected a list of parameters ({path, values | range | distribution}), found " +
                                      describe(node));
      return;
    }
    std::set<std::string> names(set_paths_.begin(), set_paths_.end());
    for (std::size_t i = 0; i < node.size(); ++i) {
      const YAML::Node item = node[i];
      const KeyPath ip = path.index(i);
      MapReader r(ctx_, item, ip, parameterKeys(), "a parameter: a map {path, values | range | distribution}", mark);
      if (!r.ok()) continue;
      StudyParameter p;
      p.mark = r.mark();
      bool ok = true;
      if (r.has("path")) {
        const auto t = readText(ctx_, r.value("path"), r.path("path"), r.valueMark("path"), "a key path");
        std::string why;
        const std::optional<KeyPath> kp = t ? KeyPath::parse(*t, &why) : std::nullopt;
        if (t && (!kp || kp->isRoot())) {
          ctx_.diag.error(r.valueMark("path"), r.path("path"), "bad key path '" + *t + "': " + (why.empty() ? "the root" : why));
          ok = false;
        } else if (kp) {
          p.path = kp->str();
          if (std::find(set_paths_.begin(), set_paths_.end(), p.path) != set_paths_.end()) {
            ctx_.diag.error(r.valueMark("path"), r.path("path"), "'" + p.path + "' is also in the study's set: a parameter varies, a set value is fixed");
            ok = false;
          }
        } else {
          ok = false;
        }
      } else {
        ok = false;
      }
      p.name = p.path;
      if (r.has("name")) {
        const auto t = readText(ctx_, r.value("name"), r.path("name"), r.valueMark("name"), "a column name");
        if (t) p.name = *t;
      }
      if (ok) {
        const SourceMark nm = r.has("name") ? r.valueMark("name") : r.valueMark("path");
        const KeyPath np = r.has("name") ? r.path("name") : r.path("path");
        if (p.name.empty() || p.name.find_first_of(",\"\n\r:") != std::string::npos)
          ctx_.diag.error(nm, np, "'" + p.name + "' cannot be a column name (no comma, quote, colon or line break): give the parameter a name");
        else if (std::find(std::begin(kFixedColumns), std::end(kFixedColumns), p.name) != std::end(kFixedColumns))
          ctx_.diag.error(nm, np, "'" + p.name + "' is a column of every table: give the parameter another name");
        else if (!names.insert(p.name).second)
          ctx_.diag.error(nm, np, "duplicate parameter '" + p.name + "'");
      }
      const int given = int(r.has("values")) + int(r.has("range")) + int(r.has("distribution"));
      if (given != 1) {
        ctx_.diag.error(r.mark(), ip,
                        given == 0 ? "a parameter needs its values: one of values, range or distribution"
                                   : "values, range and distribution are alternatives: give one");
        continue;
      }
      bool read = false;
      if (r.has("values")) read = readValues(p, r.value("values"), r.path("values"), r.valueMark("values"));
      if (r.has("range")) read = readRange(p, r.value("range"), r.path("range"), r.valueMark("range"));
      if (r.has("distribution"))
        read = readDistribution(p, r.value("distribution"), r.path("distribution"), r.valueMark("distribution"));
      if (!read || !ok) continue;
      if (s_.design.type == DesignType::Grid && p.levels.empty()) {
        ctx_.diag.error(r.mark(), ip,
                        p.kind == StudyParameter::Kind::Distribution
                            ? "a distribution needs a random or lhs design (design: {type: random, samples: N})"
                            : "a range in a grid needs its number of values (range.steps), or a random or lhs design");
        continue;
      }
      s_.parameters.push_back(std::move(p));
    }
    if (s_.design.type == DesignType::Grid && s_.parameters.size() == node.size()) {
      long total = 1;
      for (const StudyParameter& p : s_.parameters) {
        if (total > kMaxPoints / static_cast<long>(p.levels.size())) {
          ctx_.diag.error(mark, path, "the grid has more than " + std::to_string(kMaxPoints) + " points");
          return;
        }
        total *= static_cast<long>(p.levels.size());
      }
    }
  }

  bool readValues(StudyParameter& p, const YAML::Node& node, const KeyPath& path, SourceMark mark) {
    p.kind = StudyParameter::Kind::Values;
    if (!node.IsSequence() || node.size() == 0) {
      ctx_.diag.error(mark, path, "expected a list of values such as [1, 2, 3], found " + describe(node));
      return false;
    }
    bool ok = true;
    std::set<std::string> seen;
    for (std::size_t k = 0; k < node.size(); ++k) {
      const YAML::Node v = node[k];
      const SourceMark m = markOf(v).known() ? markOf(v) : mark;
      if (!v.IsScalar()) {
        ctx_.diag.error(m, path.index(k), "expected a number or a string, found " + describe(v));
        ok = false;
        continue;
      }
      StudyValue sv{valueText(v), 0.0, false, v.Scalar()};
      double x = 0.0;
      if (isPlainScalar(v) && parseNumber(v.Scalar(), &x) == NumberParse::Ok) {
        if (!std::isfinite(x)) {
          ctx_.diag.error(m, path.index(k), "must be a finite number, found " + v.Scalar());
          ok = false;
          continue;
        }
        sv = numberValue(x);
      } else {
        p.numeric = false;
      }
      if (!seen.insert(sv.text).second) {
        ctx_.diag.error(m, path.index(k), "duplicate value " + sv.text + " (the same run twice)");
        ok = false;
        continue;
      }
      p.levels.push_back(sv);
    }
    return ok;
  }

  bool readRange(StudyParameter& p, const YAML::Node& node, const KeyPath& path, SourceMark mark) {
    p.kind = StudyParameter::Kind::Range;
    MapReader r(ctx_, node, path, rangeKeys(), "a range {from, to, steps, scale}", mark);
    if (!r.ok() || !r.has("from") || !r.has("to")) return false;
    const auto from = readFiniteNumber(ctx_, r, "from", "");
    const auto to = readFiniteNumber(ctx_, r, "to", "");
    bool log = false;
    if (r.has("scale")) {
      const auto c = readChoice(ctx_, r.value("scale"), r.path("scale"), r.valueMark("scale"), {"linear", "log"});
      if (!c) return false;
      log = *c == "log";
    }
    std::optional<long> steps;
    if (r.has("steps")) {
      steps = readInteger(ctx_, r.value("steps"), r.path("steps"), r.valueMark("steps"));
      if (!steps) return false;
      if (*steps < 2 || *steps > kMaxPoints) {
        ctx_.diag.error(r.valueMark("steps"), r.path("steps"),
                        "must be 2.." + std::to_string(kMaxPoints) + " (the ends included), found " + std::to_string(*steps));
        return false;
      }
    }
    if (!from || !to) return false;
    if (!(*from < *to)) {
      ctx_.diag.error(r.valueMark("to"), r.path("to"), "must be > from (" + shortestDecimal(*from) + "), found " + shortestDecimal(*to));
      return false;
    }
    if (log && !(*from > 0)) {
      ctx_.diag.error(r.valueMark("from"), r.path("from"), "a log scale needs from > 0, found " + shortestDecimal(*from));
      return false;
    }
    p.dist = log ? StudyParameter::Dist::LogUniform : StudyParameter::Dist::Uniform;
    p.a = *from;
    p.b = *to;
    if (steps) {
      for (long k = 0; k < *steps; ++k) {
        const double f = static_cast<double>(k) / static_cast<double>(*steps - 1);
        double v = log ? std::exp(std::log(*from) + f * (std::log(*to) - std::log(*from))) : *from + f * (*to - *from);
        if (k == 0) v = *from;
        if (k == *steps - 1) v = *to;
        p.levels.push_back(numberValue(v));
      }
    }
    return true;
  }

  bool readDistribution(StudyParameter& p, const YAML::Node& node, const KeyPath& path, SourceMark mark) {
    p.kind = StudyParameter::Kind::Distribution;
    MapReader r(ctx_, node, path, distributionKeys(), "a distribution {type: uniform|log-uniform|normal, ...}", mark);
    if (!r.ok() || !r.has("type")) return false;
    const auto c = readChoice(ctx_, r.value("type"), r.path("type"), r.valueMark("type"), {"uniform", "log-uniform", "normal"});
    if (!c) return false;
    const bool normal = *c == "normal";
    const std::vector<std::string> need = normal ? std::vector<std::string>{"mean", "sd"} : std::vector<std::string>{"low", "high"};
    const std::vector<std::string> other = normal ? std::vector<std::string>{"low", "high"} : std::vector<std::string>{"mean", "sd"};
    bool ok = true;
    for (const std::string& k : other)
      if (r.has(k)) {
        ctx_.diag.error(r.keyMark(k), r.path(k), "a " + *c + " distribution has no " + k + " (it takes " + need[0] + " and " + need[1] + ")");
        ok = false;
      }
    std::optional<double> v[2];
    for (int k = 0; k < 2; ++k) {
      if (!r.has(need[static_cast<std::size_t>(k)])) {
        ctx_.diag.error(r.mark(), r.path(need[static_cast<std::size_t>(k)]),
                        "missing required key '" + need[static_cast<std::size_t>(k)] + "' (of a " + *c + " distribution)");
        ok = false;
        continue;
      }
      v[k] = readFiniteNumber(ctx_, r, need[static_cast<std::size_t>(k)], "");
      ok = ok && v[k].has_value();
    }
    if (!ok) return false;
    if (normal) {
      if (!(*v[1] > 0)) {
        ctx_.diag.error(r.valueMark("sd"), r.path("sd"), "must be > 0, found " + shortestDecimal(*v[1]));
        return false;
      }
      p.dist = StudyParameter::Dist::Normal;
    } else {
      if (!(*v[0] < *v[1])) {
        ctx_.diag.error(r.valueMark("high"), r.path("high"), "must be > low (" + shortestDecimal(*v[0]) + "), found " + shortestDecimal(*v[1]));
        return false;
      }
      if (*c == "log-uniform" && !(*v[0] > 0)) {
        ctx_.diag.error(r.valueMark("low"), r.path("low"), "a log-uniform distribution needs low > 0, found " + shortestDecimal(*v[0]));
        return false;
      }
      p.dist = *c == "log-uniform" ? StudyParameter::Dist::LogUniform : StudyParameter::Dist::Uniform;
    }
    p.a = *v[0];
    p.b = *v[1];
    return true;
  }

  void readMetrics(const YAML::Node& node, const KeyPath& path) {
    if (!node.IsSequence() || node.size() == 0) {
      ctx_.diag.error(s_.metrics_mark, path, "expected a list of metrics such as [W_in, positive_work.*], found " + describe(node));
      return;
    }
    for (std::size_t k = 0; k < node.size(); ++k) {
      const SourceMark m = markOf(node[k]).known() ? markOf(node[k]) : s_.metrics_mark;
      const auto t = readText(ctx_, node[k], path.index(k), m, "a metric name");
      if (!t) continue;
      s_.metrics.push_back(*t);
      s_.metric_marks.push_back(m);
    }
  }

  Study& s_;
  SourceMarks marks_;
  ReadContext ctx_;
  std::vector<std::string> set_paths_;
};

}  // namespace

StudyValue StudyParameter::quantile(double u) const {
  if (!levels.empty()) {
    const std::size_t k = levels.size();
    return levels[std::min(k - 1, static_cast<std::size_t>(u * static_cast<double>(k)))];
  }
  switch (dist) {
    case Dist::Uniform: return numberValue(a + u * (b - a));
    case Dist::LogUniform: return numberValue(std::exp(std::log(a) + u * (std::log(b) - std::log(a))));
    case Dist::Normal: return numberValue(a + b * normalQuantile(u));
  }
  return numberValue(a);
}

bool readStudyFile(const std::string& path, std::string* text, std::string* error) {
  return readTextFile(path, text, error, kMaxConfigFileSize, "a study file");
}

StudyLoad loadStudy(const std::string& text, const std::string& source) {
  StudyLoad res{std::nullopt, Diagnostics(source)};
  Study s;
  s.source = source;
  YAML::Node doc;
  if (!checkYamlText(text, res.diagnostics)) return res;  // binary bytes: not "syntax error"
  try {
    bool stuck = false;
    const std::vector<YAML::Mark> starts = documentStarts(text, &stuck);
    if (stuck) {
      res.diagnostics.error(markOf(starts[0]), "", "syntax error: unexpected text (a stray ','?)");
      return res;
    }
    if (starts.size() > 1)
      res.diagnostics.error(markOf(starts[1]), "", "the file holds more than one YAML document; a study is one");
    doc = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    res.diagnostics.error(markOf(e.mark), "", "syntax error: " + e.msg);
    return res;
  }
  if (!doc.IsDefined() || doc.IsNull()) {
    res.diagnostics.error({1, 1}, "", "the study is empty; it needs a config and parameters");
    return res;
  }
  StudyReader(s, res.diagnostics).run(doc);
  if (res.diagnostics.empty()) res.study = std::move(s);
  return res;
}

std::uint64_t fnv1a(const std::string& text, std::uint64_t h) {
  for (unsigned char c : text) {
    h ^= c;
    h *= 1099511628211ull;
  }
  return h;
}

std::string runId(const Study& study, const std::vector<StudyValue>& values) {
  std::uint64_t h = fnv1a("");
  for (std::size_t j = 0; j < study.parameters.size(); ++j)
    h = fnv1a(study.parameters[j].path + "=" + values[j].text + "\n", h);
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

std::vector<DesignPoint> expandDesign(const Study& study, long* duplicates) {
  const std::size_t np = study.parameters.size();
  std::vector<std::vector<StudyValue>> rows;
  if (study.design.type == DesignType::Grid) {
    std::size_t total = 1;
    for (const StudyParameter& p : study.parameters) total *= p.levels.size();
    rows.reserve(total);
    std::vector<std::size_t> at(np, 0);
    for (std::size_t n = 0; n < total; ++n) {
      std::vector<StudyValue> v(np);
      for (std::size_t j = 0; j < np; ++j) v[j] = study.parameters[j].levels[at[j]];
      rows.push_back(std::move(v));
      for (std::size_t j = np; j-- > 0;) {  // the last parameter varies fastest
        if (++at[j] < study.parameters[j].levels.size()) break;
        at[j] = 0;
      }
    }
  } else {
    const std::size_t n = static_cast<std::size_t>(study.design.samples);
    std::mt19937_64 rng(study.design.seed);
    std::vector<std::vector<std::size_t>> perm;
    if (study.design.type == DesignType::Lhs) {
      // One random permutation of the N strata per parameter (Fisher-Yates, j = x mod (i + 1)).
      for (std::size_t j = 0; j < np; ++j) {
        std::vector<std::size_t> p(n);
        for (std::size_t i = 0; i < n; ++i) p[i] = i;
        for (std::size_t i = n; i-- > 1;) std::swap(p[i], p[static_cast<std::size_t>(rng() % (i + 1))]);
        perm.push_back(std::move(p));
      }
    }
    rows.reserve(n);
    for (std::size_t i = 0; i < n; ++i) {
      std::vector<StudyValue> v(np);
      for (std::size_t j = 0; j < np; ++j) {
        double u = unit(rng);
        if (!perm.empty()) u = (static_cast<double>(perm[j][i]) + u) / static_cast<double>(n);
        v[j] = study.parameters[j].quantile(u);
      }
      rows.push_back(std::move(v));
    }
  }
  std::vector<DesignPoint> out;
  out.reserve(rows.size());
  std::unordered_set<std::string> seen;
  long dup = 0;
  for (std::vector<StudyValue>& v : rows) {
    DesignPoint p;
    p.id = runId(study, v);
    if (!seen.insert(p.id).second) {
      ++dup;
      continue;
    }
    p.index = static_cast<long>(out.size());
    p.values = std::move(v);
    out.push_back(std::move(p));
  }
  if (duplicates) *duplicates = dup;
  return out;
}

std::vector<std::string> pointOverrides(const Study& study, const DesignPoint& point) {
  std::vector<std::string> out = study.sets;
  for (std::size_t j = 0; j < study.parameters.size(); ++j)
    out.push_back(study.parameters[j].path + "=" + point.values[j].text);
  return out;
}

bool Shard::contains(const std::string& id) const {
  const std::uint64_t h = std::stoull(id, nullptr, 16);
  return static_cast<long>(h % static_cast<std::uint64_t>(n)) == k - 1;
}

std::optional<Shard> parseShard(const std::string& text, std::string* error) {
  const std::size_t slash = text.find('/');
  auto number = [](const std::string& s, long* v) {
    if (s.empty() || s.size() > 9 || s.find_first_not_of("0123456789") != std::string::npos) return false;
    *v = std::stol(s);
    return true;
  };
  Shard s;
  if (slash == std::string::npos || !number(text.substr(0, slash), &s.k) || !number(text.substr(slash + 1), &s.n) ||
      s.n < 1 || s.k < 1 || s.k > s.n) {
    *error = "--shard: expected K/N with 1 <= K <= N (the K-th of N slices, e.g. 2/3), found '" + text + "'";
    return std::nullopt;
  }
  return s;
}

std::string tableHeader(const Study& study, const std::vector<std::string>& metric_columns) {
  std::string h = "index:int,id:str";
  for (const StudyParameter& p : study.parameters) h += "," + p.name + (p.numeric ? ":f64" : ":str");
  h += ",status:str,message:str,wall_time:f64";
  for (const std::string& m : metric_columns) h += "," + m + ":f64";
  return h;
}

void appendCsvCell(std::string& out, const std::string& cell) {
  if (cell.find_first_of(",\"\n\r") == std::string::npos) {
    out += cell;
    return;
  }
  out += '"';
  for (char c : cell) {
    if (c == '"') out += '"';
    out += c;
  }
  out += '"';
}

std::vector<std::string> csvCells(const std::string& line, std::size_t count) {
  std::vector<std::string> out;
  std::size_t i = 0;
  while (out.size() < count && i <= line.size()) {
    std::string cell;
    if (i < line.size() && line[i] == '"') {
      for (++i; i < line.size(); ++i) {
        if (line[i] == '"') {
          if (i + 1 < line.size() && line[i + 1] == '"') {
            cell += '"';
            ++i;
          } else {
            ++i;
            break;
          }
        } else {
          cell += line[i];
        }
      }
    } else {
      const std::size_t comma = line.find(',', i);
      cell = line.substr(i, comma == std::string::npos ? std::string::npos : comma - i);
      i = comma == std::string::npos ? line.size() : comma;
    }
    out.push_back(std::move(cell));
    if (i >= line.size()) break;
    ++i;  // the comma
  }
  return out;
}

}  // namespace exosim
