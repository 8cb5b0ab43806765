// exosim — the signals of a config (docs/config.md, "Signals"): numbers, sines, PD motors
// and tables, whose CSV files are read here (their errors located in them).
#include <sys/stat.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <vector>

#include "loader.hpp"
#include "table_csv.hpp"

namespace exosim {

const SignalUse kTorqueUse{"[N m]", true, exodyn::Table::Interpolation::Linear, false};
const SignalUse kAxialUse{"[N]", false, exodyn::Table::Interpolation::Linear, false};
const SignalUse kReferenceUse{"[rad]", false, exodyn::Table::Interpolation::Linear, true};
const SignalUse kDeltaUse{"[m]", false, exodyn::Table::Interpolation::Cubic, false};

std::string angleUnit(const char* unit, bool degrees) {
  std::string u = unit;
  if (!degrees) return u;
  const std::size_t p = u.find("rad");
  if (p != std::string::npos) u.replace(p, 3, "deg");
  return u;
}

std::string rounded(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

namespace {

std::string signalForms(const SignalUse& use, bool degrees) {
  return "a number " + angleUnit(use.unit, degrees && use.angle) +
         " or a map {sine: {...}}, {table: {...}}" + (use.allow_pd ? " or {pd: {...}}" : "");
}

/// The largest table file read [bytes] (a table of 2 numbers a row: some 10 million rows).
constexpr long long kMaxTableFileSize = 256LL << 20;

bool isAbsolutePath(const std::string& p) { return !p.empty() && p[0] == '/'; }

/// `p` made absolute (symbolic links resolved), for --print-config; as given if that fails.
std::string absolutePath(const std::string& p) {
  char* real = ::realpath(p.c_str(), nullptr);
  if (!real) return p;
  std::string out = real;
  std::free(real);
  return out;
}

}  // namespace

std::optional<exodyn::Torque> SignalReader::read(const YAML::Node& node, const KeyPath& path,
                                                 SourceMark mark, const SignalUse& use) {
  if (!node.IsMap()) {
    if (isPlainScalar(node)) {
      double v = 0;
      if (parseNumber(node.Scalar(), &v) != NumberParse::NotANumber) {
        const std::string unit = angleUnit(use.unit, use.angle && degrees());
        const auto c = readFiniteNumber(ctx_, node, path, mark, unit.c_str());
        if (!c) return std::nullopt;
        return exodyn::Torque::open(exodyn::Signal::constant(use.angle ? *c * angleScale() : *c));
      }
    }
    ctx_.diag.error(mark, path,
                    "expected " + signalForms(use, degrees()) + ", found " + describe(node));
    return std::nullopt;
  }
  if (node.size() == 0) {
    ctx_.diag.error(mark, path, "expected " + signalForms(use, degrees()) + ", found an empty map");
    return std::nullopt;
  }
  MapReader m(ctx_, node, path, signalKindKeys(), signalForms(use, degrees()), mark);
  if (!m.ok()) return std::nullopt;
  std::vector<std::string> kinds;
  for (auto it = node.begin(); it != node.end(); ++it) {
    const YAML::Node k = it->first;
    if (k.IsScalar() && m.has(k.Scalar()) &&
        std::find(kinds.begin(), kinds.end(), k.Scalar()) == kinds.end())
      kinds.push_back(k.Scalar());
  }
  if (kinds.empty()) return std::nullopt;  // only unknown keys: reported
  if (kinds.size() > 1) {
    ctx_.diag.error(m.keyMark(kinds[1]), path.key(kinds[1]),
                    "a signal has one kind: '" + kinds[0] + "' and '" + kinds[1] +
                        "' are both given");
    return std::nullopt;
  }
  const std::string& kind = kinds[0];
  if (kind == "sine") {
    const auto sig = readSine(m, use);
    if (!sig) return std::nullopt;
    return exodyn::Torque::open(*sig);
  }
  if (kind == "table") {
    const auto sig = readTable(m, use);
    if (!sig) return std::nullopt;
    return exodyn::Torque::open(*sig);
  }
  // pd
  if (!use.allow_pd) {
    ctx_.diag.error(m.keyMark("pd"), path.key("pd"),
                    use.angle
                        ? "a PD motor's reference is a number, sine or table, not another PD motor"
                        : "a PD motor drives an angle: only the torques force.phi and force.psi "
                          "can be one; this signal is a number, sine or table");
    return std::nullopt;
  }
  MapReader pd(ctx_, m.value("pd"), path.key("pd"), pdKeys(), "a map of PD gains (kp, kd, reference)",
               m.valueMark("pd"));
  if (!pd.ok()) return std::nullopt;
  bool ok = pd.has("kp") && pd.has("reference");
  double gains[2] = {0.0, 0.0};
  const char* const gain_keys[2] = {"kp", "kd"};
  for (int k = 0; k < 2; ++k) {
    const std::string key = gain_keys[k];
    if (!pd.has(key)) continue;
    const auto v = readFiniteNumber(ctx_, pd, key, pd.spec(key).unit);
    if (!v) {
      ok = false;
    } else if (*v < 0) {
      ctx_.diag.error(pd.valueMark(key), pd.path(key),
                      "must be >= 0 " + std::string(pd.spec(key).unit) + ", found " +
                          pd.value(key).Scalar());
      ok = false;
    } else {
      gains[k] = *v;
    }
  }
  std::optional<exodyn::Torque> ref;
  if (pd.has("reference"))
    ref = read(pd.value("reference"), pd.path("reference"), pd.valueMark("reference"),
                    kReferenceUse);
  if (!ok || !ref) return std::nullopt;
  return exodyn::Torque::pd(ref->signal, gains[0], gains[1]);
}

std::optional<exodyn::Signal> SignalReader::readSine(const MapReader& kind, const SignalUse& use) {
  MapReader m(ctx_, kind.value("sine"), kind.path("sine"), sineKeys(),
              "a map of sine parameters (offset, amplitude, omega, phase)", kind.valueMark("sine"));
  if (!m.ok()) return std::nullopt;
  bool ok = m.has("amplitude") && m.has("omega");
  double v[4] = {0.0, 0.0, 0.0, 0.0};
  const char* const keys[4] = {"offset", "amplitude", "omega", "phase"};
  // Under `angles: deg` the phase is in degrees, and so are the offset and amplitude of a
  // PD reference; omega stays in rad/s (docs/config.md, "Angles in degrees").
  const bool angle[4] = {use.angle, use.angle, false, true};
  for (int k = 0; k < 4; ++k) {
    if (!m.has(keys[k])) continue;
    const std::string unit = angleUnit(k < 2 ? use.unit : m.spec(keys[k]).unit, angle[k] && degrees());
    const auto x = readFiniteNumber(ctx_, m, keys[k], unit.c_str());
    if (x)
      v[k] = angle[k] ? *x * angleScale() : *x;
    else
      ok = false;
  }
  if (!ok) return std::nullopt;
  return exodyn::Signal::sine(v[0], v[1], v[2], v[3]);
}

std::optional<exodyn::Signal> SignalReader::readTable(const MapReader& kind, const SignalUse& use) {
  MapReader m(ctx_, kind.value("table"), kind.path("table"), tableKeys(),
              "a map of table settings (file, interpolation, periodic)", kind.valueMark("table"));
  if (!m.ok()) return std::nullopt;
  bool ok = m.has("file");
  exodyn::Table::Interpolation interp = use.interpolation;
  bool periodic = false;
  if (m.has("interpolation")) {
    const auto c = readChoice(ctx_, m.value("interpolation"), m.path("interpolation"),
                              m.valueMark("interpolation"), {"linear", "cubic"});
    if (c)
      interp = *c == "cubic" ? exodyn::Table::Interpolation::Cubic : exodyn::Table::Interpolation::Linear;
    else
      ok = false;
  }
  if (m.has("periodic")) {
    const auto b = readBool(ctx_, m.value("periodic"), m.path("periodic"), m.valueMark("periodic"));
    if (b)
      periodic = *b;
    else
      ok = false;
  }
  double scale = 1.0;
  if (m.has("scale")) {
    const auto x = readFiniteNumber(ctx_, m, "scale", "");
    if (!x) {
      ok = false;
    } else if (*x == 0) {
      ctx_.diag.error(m.valueMark("scale"), m.path("scale"),
                      "must not be 0 (a signal that is 0 is the number 0), found " +
                          m.value("scale").Scalar());
      ok = false;
    } else {
      scale = *x;
    }
  }
  // One product, so that --print-config's `scale` (this factor, under angles: rad)
  // gives back the same values bit for bit.
  if (use.angle) scale *= angleScale();
  if (!m.has("file")) return std::nullopt;
  const auto name = readText(ctx_, m.value("file"), m.path("file"), m.valueMark("file"),
                             "a file name (a CSV file of time, value rows)");
  if (!name) return std::nullopt;
  if (name->empty()) {
    ctx_.diag.error(m.valueMark("file"), m.path("file"), "a file name must not be empty");
    return std::nullopt;
  }
  const std::string path = isAbsolutePath(*name) || base_dir_.empty() || base_dir_ == "."
                               ? *name
                               : (base_dir_ == "/" ? "/" : base_dir_ + "/") + *name;
  // Only regular files of sane size: a device (/dev/zero) or a FIFO could block or never end.
  struct stat st {};
  if (::stat(path.c_str(), &st) == 0 && !S_ISREG(st.st_mode)) {
    ctx_.diag.ioError(m.valueMark("file"), m.path("file"),
                    "cannot read '" + path + "': " +
                        (S_ISDIR(st.st_mode) ? "Is a directory" : "not a regular file"));
    return std::nullopt;
  }
  if (::stat(path.c_str(), &st) == 0 && st.st_size > kMaxTableFileSize) {
    ctx_.diag.ioError(m.valueMark("file"), m.path("file"),
                    "cannot read '" + path + "': " + std::to_string(st.st_size) +
                        " bytes, more than a table file may have (" +
                        std::to_string(kMaxTableFileSize) + ")");
    return std::nullopt;
  }
  std::string text, error;
  if (!readTextFile(path, &text, &error)) {
    ctx_.diag.ioError(m.valueMark("file"), m.path("file"), error);
    return std::nullopt;
  }
  // The file is read even if a setting is wrong: its own errors are reported too.
  std::vector<CsvError> errors;
  auto table = makeTable(text, interp, periodic, &errors);
  for (const CsvError& e : errors)
    ctx_.diag.errorIn(path, e.mark, m.valueMark("file"), m.path("file"), e.message);
  if (!table || !ok) return std::nullopt;
  if (scale != 1.0) {
    std::vector<double> values = table->values();
    for (double& x : values) x *= scale;
    for (double x : values)
      if (!std::isfinite(x)) {
        ctx_.diag.error(m.valueMark("scale"), m.path("scale"),
                        "scale " + m.value("scale").Scalar() + " makes a value of '" + path +
                            "' overflow");
        return std::nullopt;
      }
    table = std::make_shared<const exodyn::Table>(table->times(), std::move(values),
                                                  table->interpolation(), table->periodic());
  }
  cfg_.tables[kind.path().str()] = TableSource{absolutePath(path), scale};
  return exodyn::Signal::fromTable(std::move(table));
}

}  // namespace exosim
