#include "config.hpp"

#include <cstdlib>
#include <sys/stat.h>
#include <yaml-cpp/eventhandler.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <map>
#include <set>
#include <sstream>

#include <exodyn/validate.hpp>

#include "json.hpp"
#include "schema.hpp"
#include "table_csv.hpp"

namespace exosim {

// ---------------------------------------------------------------------------------------
// The key tables: the one place that lists the keys of every map of the config
// (docs/config.md follows this order).

const KeyTable& rootKeys() {
  static const KeyTable t = {
      {"schema_version", Need::Optional, "", "the version of the config format, 1"},
      {"angles", Need::Optional, "", "the unit of the angle inputs: rad (the default) or deg"},
      {"gravity", Need::Optional, "[m/s^2]", "the gravity vector"},
      {"links", Need::Required, "", "the list of links"},
      {"simulation", Need::Optional, "", "the settings of exosim run"},
  };
  return t;
}

const KeyTable& linkKeys() {
  static const KeyTable t = {
      {"name", Need::Optional, "", "the link's name"},
      {"parent", Need::Optional, "", "'base' or the name of an earlier link"},
      {"mass", Need::Required, "[kg]", "the link's mass"},
      {"inertia", Need::Required, "[kg m^2]", "the transverse moment of inertia about the COM"},
      {"com_ratio", Need::Required, "", "the COM's distance from the proximal joint over the length"},
      {"rest_length", Need::Required, "[m]", "the unstretched length"},
      {"stiffness", Need::Optional, "[N/m]", "the axial stiffness"},
      {"damping", Need::Optional, "[N s/m]", "the axial viscous damping"},
      {"length", Need::Optional, "", "how the length evolves: mode elastic or prescribed"},
      {"initial", Need::Optional, "", "the initial state"},
      {"force", Need::Optional, "", "the generalized forces"},
  };
  return t;
}

const KeyTable& initialKeys() {
  static const KeyTable t = {
      {"phi", Need::Optional, "[rad]", "the azimuth"},
      {"psi", Need::Optional, "[rad]", "the elevation"},
      {"length", Need::Optional, "[m]", "the length"},
      {"phi_rate", Need::Optional, "[rad/s]", "the azimuth rate"},
      {"psi_rate", Need::Optional, "[rad/s]", "the elevation rate"},
      {"length_rate", Need::Optional, "[m/s]", "the length rate"},
  };
  return t;
}

const KeyTable& forceKeys() {
  static const KeyTable t = {
      {"phi", Need::Optional, "[N m]", "the generalized force M_phi"},
      {"psi", Need::Optional, "[N m]", "the generalized force M_psi"},
      {"axial", Need::Optional, "[N]", "the axial force F_l"},
  };
  return t;
}

const KeyTable& lengthKeys() {
  static const KeyTable t = {
      {"mode", Need::Optional, "", "elastic (the default) or prescribed"},
      {"delta", Need::Optional, "[m]", "the imposed length change delta(t) = l(t) - rest_length"},
  };
  return t;
}

const KeyTable& signalKindKeys() {
  static const KeyTable t = {
      {"sine", Need::Optional, "", "offset + amplitude sin(omega t + phase)"},
      {"table", Need::Optional, "", "values interpolated from a CSV file (time, value)"},
      {"pd", Need::Optional, "", "a PD motor tracking a reference angle (torques only)"},
  };
  return t;
}

const KeyTable& sineKeys() {
  static const KeyTable t = {
      {"offset", Need::Optional, "", "the mean value"},
      {"amplitude", Need::Required, "", "the amplitude"},
      {"omega", Need::Required, "[rad/s]", "the angular frequency"},
      {"phase", Need::Optional, "[rad]", "the phase at t = 0"},
  };
  return t;
}

const KeyTable& tableKeys() {
  static const KeyTable t = {
      {"file", Need::Required, "", "the CSV file of (time [s], value) rows"},
      {"interpolation", Need::Optional, "", "linear or cubic"},
      {"periodic", Need::Optional, "", "whether the table repeats with its time span as period"},
      {"scale", Need::Optional, "", "a factor applied to the file's values"},
  };
  return t;
}

const KeyTable& pdKeys() {
  static const KeyTable t = {
      {"kp", Need::Required, "[N m/rad]", "the proportional gain"},
      {"kd", Need::Optional, "[N m s/rad]", "the derivative gain"},
      {"reference", Need::Required, "[rad]", "the reference angle: a number, sine or table"},
  };
  return t;
}

const KeyTable& simulationKeys() {
  static const KeyTable t = {
      {"t_end", Need::Optional, "[s]", "the end time (required by exosim run)"},
      {"dt_out", Need::Optional, "[s]", "the output sample period"},
      {"method", Need::Optional, "", "bdf or adams"},
      {"rtol", Need::Optional, "", "the relative tolerance"},
      {"atol", Need::Optional, "", "the absolute tolerance: a number or one per state component"},
      {"max_step", Need::Optional, "[s]", "the largest step (0: no limit)"},
      {"max_steps", Need::Optional, "", "the step budget of the run"},
      {"cos_psi_margin", Need::Optional, "", "stop when |cos psi| of a link falls below this"},
      {"length_margin", Need::Optional, "", "stop when a length falls below this fraction of its rest_length"},
  };
  return t;
}

// ---------------------------------------------------------------------------------------

std::vector<std::string> Config::coordinateNames() const {
  const int n = nlinks();
  std::vector<std::string> out(static_cast<std::size_t>(3 * n));
  for (int i = 0; i < n; ++i) {
    const std::string k = std::to_string(i + 1);
    out[static_cast<std::size_t>(model.idxPhi(i))] = "phi_" + k;
    out[static_cast<std::size_t>(model.idxPsi(i))] = "psi_" + k;
    out[static_cast<std::size_t>(model.idxLength(i))] = "l_" + k;
  }
  return out;
}

std::vector<std::string> Config::stateNames() const {
  const int n = nlinks();
  std::vector<std::string> coords;
  for (int i = 0; i < n; ++i) coords.push_back("phi_" + std::to_string(i + 1));
  for (int i = 0; i < n; ++i) coords.push_back("psi_" + std::to_string(i + 1));
  for (int i = 0; i < n; ++i)
    if (inputs[static_cast<std::size_t>(i)].length_mode == exodyn::LengthMode::Elastic)
      coords.push_back("l_" + std::to_string(i + 1));
  std::vector<std::string> out = coords;
  for (const std::string& name : coords) out.push_back("d" + name);
  return out;
}

KeyPath Config::linkPath(int i) {
  return KeyPath().key("links").index(static_cast<std::size_t>(i));
}

namespace {

using Member = double exodyn::Link::*;
struct ModelField {
  const char* key;
  Member member;
};
const ModelField kModelFields[] = {
    {"mass", &exodyn::Link::mass},           {"inertia", &exodyn::Link::inertia},
    {"com_ratio", &exodyn::Link::com_ratio}, {"rest_length", &exodyn::Link::rest_length},
    {"stiffness", &exodyn::Link::stiffness}, {"damping", &exodyn::Link::damping},
};

// Order of the initial-state keys in StagedLink::state.
enum StateIndex { kPhi, kPsi, kLength, kPhiRate, kPsiRate, kLengthRate, kStateSize };
const char* const kStateKeys[kStateSize] = {"phi", "psi", "length", "phi_rate", "psi_rate", "length_rate"};
const bool kIsAngle[kStateSize] = {true, true, false, true, true, false};

/// A link as read, before the model is built.
struct StagedLink {
  bool is_map = false;
  exodyn::Link link;
  /// Fields whose value is not from the file because reading it failed or a required key
  /// is missing: validate() issues about them would be noise.
  std::set<std::string> placeholder;
  std::map<std::string, std::string> text;  ///< a model field's number as written
  bool parent_given = false;
  std::string parent_name;
  SourceMark parent_mark;
  double state[kStateSize] = {0, 0, 0, 0, 0, 0};
  bool length_given = false;
  exodyn::LinkInputs inputs;
  /// The length mode could not be read (a bad `length` block): checks that depend on it
  /// would be noise.
  bool mode_uncertain = false;
  bool delta_ok = false;  ///< a prescribed link's delta was read
  KeyPath delta_path;     ///< where it is
};

/// Where a signal is used: what its values are and which kinds it may be.
struct SignalUse {
  const char* unit;  ///< of its values: "[N m]", "[N]", "[rad]", "[m]"
  bool allow_pd;     ///< a torque: a PD motor may produce it
  exodyn::Table::Interpolation interpolation;  ///< a table's default
  bool angle;        ///< its values are angles (a PD reference): in degrees under `angles: deg`
};
const SignalUse kTorqueUse{"[N m]", true, exodyn::Table::Interpolation::Linear, false};
const SignalUse kAxialUse{"[N]", false, exodyn::Table::Interpolation::Linear, false};
const SignalUse kReferenceUse{"[rad]", false, exodyn::Table::Interpolation::Linear, true};
const SignalUse kDeltaUse{"[m]", false, exodyn::Table::Interpolation::Cubic, false};

/// One degree in radians: the factor of `angles: deg` (docs/config.md, "Angles in degrees").
constexpr double kDegree = 3.14159265358979323846 / 180.0;

/// A unit as shown in messages: under `angles: deg` an angle's "[rad]" or "[rad/s]" is
/// "[deg]" or "[deg/s]" (only for the keys that `angles` applies to).
std::string angleUnit(const char* unit, bool degrees) {
  std::string u = unit;
  if (!degrees) return u;
  const std::size_t p = u.find("rad");
  if (p != std::string::npos) u.replace(p, 3, "deg");
  return u;
}

std::string signalForms(const SignalUse& use, bool degrees) {
  return "a number " + angleUnit(use.unit, degrees && use.angle) +
         " or a map {sine: {...}}, {table: {...}}" + (use.allow_pd ? " or {pd: {...}}" : "");
}

/// A derived number in a message, to 6 significant digits (not as written in the file).
std::string rounded(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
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

/// The directory part of a file name ("" for a bare name).
std::string directoryOf(const std::string& path) {
  const std::size_t slash = path.rfind('/');
  if (slash == std::string::npos) return "";
  return slash == 0 ? "/" : path.substr(0, slash);
}

bool isInteger(const std::string& s) {
  if (s.empty()) return false;
  for (std::size_t i = (s[0] == '-' || s[0] == '+') ? 1 : 0; i < s.size(); ++i)
    if (s[i] < '0' || s[i] > '9') return false;
  return s.size() > 1 || (s[0] != '-' && s[0] != '+');
}

/// Reads validate()'s printed numbers back ("nan", "inf" included).
bool readBack(const std::string& t, double* v) {
  if (t == "nan" || t == "-nan") {
    *v = std::numeric_limits<double>::quiet_NaN();
    return true;
  }
  if (t == "inf" || t == "-inf") {
    *v = t[0] == '-' ? -std::numeric_limits<double>::infinity()
                     : std::numeric_limits<double>::infinity();
    return true;
  }
  return parseNumber(t, v) == NumberParse::Ok;
}

bool sameNumber(double a, double b) { return a == b || (std::isnan(a) && std::isnan(b)); }

/// A validate() message in the CLI's form: the key path already names the field, so
/// "mass must be > 0 [kg], found -1" becomes "must be > 0 [kg], found -1"; and the found
/// value is shown as written in the file when it is the same number.
std::string tidy(const exodyn::ModelIssue& issue, const std::string* written) {
  std::string m = issue.message;
  const std::string prefix = issue.field + " must ";
  if (!issue.field.empty() && m.compare(0, prefix.size(), prefix) == 0)
    m = m.substr(issue.field.size() + 1);
  const std::string found = ", found ";
  const std::size_t p = m.rfind(found);
  if (written && p != std::string::npos) {
    double a = 0, b = 0;
    if (readBack(m.substr(p + found.size()), &a) &&
        parseNumber(*written, &b) == NumberParse::Ok && sameNumber(a, b))
      m = m.substr(0, p + found.size()) + *written;
  }
  return m;
}

std::string tabHint(const std::string& text, const YAML::Mark& mark) {
  if (mark.line < 0) return "";
  std::size_t pos = 0;
  for (int l = 0; l < mark.line && pos != std::string::npos; ++l) {
    pos = text.find('\n', pos);
    if (pos != std::string::npos) ++pos;
  }
  if (pos == std::string::npos) return "";
  for (; pos < text.size() && (text[pos] == ' ' || text[pos] == '\t'); ++pos)
    if (text[pos] == '\t') return " (a tab in the indentation: YAML indents with spaces only)";
  return "";
}

/// Records where each YAML document starts, building nothing.
class DocumentStarts : public YAML::EventHandler {
 public:
  std::vector<YAML::Mark> starts;
  void OnDocumentStart(const YAML::Mark& mark) override { starts.push_back(mark); }
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark&, YAML::anchor_t) override {}
  void OnAlias(const YAML::Mark&, YAML::anchor_t) override {}
  void OnScalar(const YAML::Mark&, const std::string&, YAML::anchor_t, const std::string&) override {}
  void OnSequenceStart(const YAML::Mark&, const std::string&, YAML::anchor_t,
                       YAML::EmitterStyle::value) override {}
  void OnSequenceEnd() override {}
  void OnMapStart(const YAML::Mark&, const std::string&, YAML::anchor_t,
                  YAML::EmitterStyle::value) override {}
  void OnMapEnd() override {}
};

/// The start marks of the first two documents of `text` (fewer if it has fewer). Throws
/// YAML::Exception on a syntax error. Sets `stuck` if the parser makes no progress: on a
/// stray ',' yaml-cpp 0.7 returns the same empty document forever, and YAML::LoadAll then
/// allocates until memory runs out (jbeder/yaml-cpp#1040, fixed upstream after 0.8).
std::vector<YAML::Mark> documentStarts(const std::string& text, bool* stuck) {
  std::istringstream in(text);
  YAML::Parser parser(in);
  DocumentStarts d;
  *stuck = false;
  while (d.starts.size() < 2 && parser.HandleNextDocument(d)) {
    if (d.starts.size() == 2 && d.starts[1].pos == d.starts[0].pos) {
      *stuck = true;
      d.starts.pop_back();
      break;
    }
  }
  return d.starts;
}

class Loader {
 public:
  Loader(ReadContext& ctx, Config& cfg, std::string base_dir)
      : ctx_(ctx), cfg_(cfg), base_dir_(std::move(base_dir)) {}

  void run(const YAML::Node& doc) {
    MapReader root(ctx_, doc, KeyPath(), rootKeys(),
                   "a map of top-level keys (schema_version, gravity, links, simulation)", {1, 1});
    if (!root.ok()) return;
    if (root.has("schema_version")) readSchemaVersion(root);
    if (root.has("angles")) readAngles(root);  // before the links, whose angles it scales
    if (root.has("gravity")) readGravity(root);
    if (root.has("links")) readLinks(root.value("links"), root.path("links"), root.valueMark("links"));
    if (root.has("simulation")) readSimulation(root);
    resolveParents();
    build();
    checkModel();
    checkPrescribed();
    checkAtolSize();
  }

 private:
  void readSchemaVersion(const MapReader& root) {
    const auto v = readInteger(ctx_, root.value("schema_version"), root.path("schema_version"),
                               root.valueMark("schema_version"));
    if (!v) return;
    if (*v != kSchemaVersion) {
      ctx_.diag.error(root.valueMark("schema_version"), root.path("schema_version"),
                      "unsupported schema_version " + std::to_string(*v) +
                          "; this exosim reads schema_version " + std::to_string(kSchemaVersion));
      return;
    }
    cfg_.schema_version = static_cast<int>(*v);
  }

  /// `angles: rad|deg` (docs/config.md, "Angles in degrees").
  void readAngles(const MapReader& root) {
    const auto c = readChoice(ctx_, root.value("angles"), root.path("angles"),
                              root.valueMark("angles"), {"rad", "deg"});
    if (c && *c == "deg") {
      angle_scale_ = kDegree;
      cfg_.angles_in_degrees = true;
    }
  }
  bool degrees() const { return cfg_.angles_in_degrees; }

  void readGravity(const MapReader& root) {
    const YAML::Node& g = root.value("gravity");
    const KeyPath path = root.path("gravity");
    if (!g.IsSequence() || g.size() != 3) {
      ctx_.diag.error(root.valueMark("gravity"), path,
                      "expected a sequence of 3 numbers [m/s^2] such as [0, 0, -9.81], found " +
                          describe(g));
      gravity_placeholder_ = true;
      return;
    }
    for (std::size_t k = 0; k < 3; ++k) {
      const YAML::Node& e = g[k];
      const KeyPath ep = path.index(k);
      const SourceMark m = e.IsNull() ? root.valueMark("gravity") : markOf(e);
      ctx_.marks.set(ep, m);
      const auto v = readNumber(ctx_, e, ep, m, "[m/s^2]");
      if (!v) {
        gravity_placeholder_ = true;
        continue;
      }
      gravity_[static_cast<Eigen::Index>(k)] = *v;
      gravity_text_[k] = e.Scalar();
    }
  }

  void readLinks(const YAML::Node& node, const KeyPath& path, SourceMark mark) {
    if (!node.IsSequence()) {
      ctx_.diag.error(mark, path,
                      "expected a sequence of links (one '- ' item per link), found " +
                          describe(node));
      return;
    }
    links_ok_ = true;
    for (std::size_t i = 0; i < node.size(); ++i) readLink(node[i], static_cast<int>(i), mark);
  }

  void readLink(const YAML::Node& node, int i, SourceMark seq_mark) {
    StagedLink s;
    const KeyPath lp = Config::linkPath(i);
    s.link.name = "link" + std::to_string(i + 1);
    s.link.parent = i == 0 ? exodyn::kBase : i - 1;
    const SourceMark null_mark = markOf(node).known() ? markOf(node) : seq_mark;
    MapReader r(ctx_, node, lp, linkKeys(),
                "a map of link parameters (mass, inertia, com_ratio, rest_length, ...)", null_mark);
    s.is_map = r.ok();
    if (!s.is_map) {
      links_.push_back(s);
      return;
    }
    if (r.has("name")) readName(r, s);
    if (r.has("parent")) {
      const auto t = readText(ctx_, r.value("parent"), r.path("parent"), r.valueMark("parent"),
                              "'base' or the name of an earlier link");
      if (t) {
        s.parent_given = true;
        s.parent_name = *t;
        s.parent_mark = r.valueMark("parent");
      } else {
        s.placeholder.insert("parent");
      }
    }
    for (const ModelField& f : kModelFields) {
      if (!r.has(f.key)) {
        if (r.spec(f.key).need == Need::Required) s.placeholder.insert(f.key);
        continue;
      }
      const auto v = readNumber(ctx_, r, f.key);
      if (!v) {
        s.placeholder.insert(f.key);
        continue;
      }
      s.link.*f.member = *v;
      s.text[f.key] = r.value(f.key).Scalar();
    }
    if (r.has("length")) readLength(r, s);
    if (r.has("initial")) readInitial(r, s);
    if (r.has("force")) readForce(r, s);
    links_.push_back(s);
  }

  void readName(const MapReader& r, StagedLink& s) {
    const auto t = readText(ctx_, r.value("name"), r.path("name"), r.valueMark("name"), "a name");
    if (!t) {
      s.placeholder.insert("name");
    } else if (t->empty()) {
      ctx_.diag.error(r.valueMark("name"), r.path("name"), "a link name must not be empty");
      s.placeholder.insert("name");
    } else if (*t == "base") {
      ctx_.diag.error(r.valueMark("name"), r.path("name"),
                      "'base' is reserved for the fixed point O (a parent: base); choose another name");
      s.placeholder.insert("name");
    } else {
      s.link.name = *t;
    }
  }

  void readInitial(const MapReader& link, StagedLink& s) {
    MapReader m(ctx_, link.value("initial"), link.path("initial"), initialKeys(),
                "a map of initial values (phi, psi, length, phi_rate, psi_rate, length_rate)",
                link.valueMark("initial"));
    if (!m.ok()) return;
    const bool prescribed = s.inputs.length_mode == exodyn::LengthMode::Prescribed;
    for (int j = 0; j < kStateSize; ++j) {
      const std::string key = kStateKeys[j];
      if (!m.has(key)) continue;
      if (prescribed && (j == kLength || j == kLengthRate)) {
        ctx_.diag.error(m.keyMark(key), m.path(key),
                        j == kLength
                            ? "the length of a prescribed link is imposed, rest_length + delta(t): "
                              "its initial length is rest_length + delta(0); remove initial.length"
                            : "the length of a prescribed link is imposed, rest_length + delta(t): "
                              "its initial length rate is delta'(0); remove initial.length_rate");
        continue;
      }
      const std::string unit = angleUnit(m.spec(key).unit, kIsAngle[j] && degrees());
      const auto v = readFiniteAt(m.value(key), m.path(key), m.valueMark(key), unit.c_str());
      if (!v) continue;
      if (j == kLength && !(*v > 0)) {
        ctx_.diag.error(m.valueMark(key), m.path(key),
                        "must be > 0 [m], found " + m.value(key).Scalar());
        continue;
      }
      s.state[j] = kIsAngle[j] ? *v * angle_scale_ : *v;
      if (j == kLength) s.length_given = true;
    }
  }

  void readForce(const MapReader& link, StagedLink& s) {
    MapReader m(ctx_, link.value("force"), link.path("force"), forceKeys(),
                "a map of generalized forces (phi, psi, axial)", link.valueMark("force"));
    if (!m.ok()) return;
    if (m.has("phi"))
      if (auto v = readInput(m.value("phi"), m.path("phi"), m.valueMark("phi"), kTorqueUse))
        s.inputs.torque_phi = *v;
    if (m.has("psi"))
      if (auto v = readInput(m.value("psi"), m.path("psi"), m.valueMark("psi"), kTorqueUse))
        s.inputs.torque_psi = *v;
    if (m.has("axial")) {
      if (s.inputs.length_mode == exodyn::LengthMode::Prescribed) {
        ctx_.diag.error(m.keyMark("axial"), m.path("axial"),
                        "the length of a prescribed link is imposed: its axial force is an "
                        "output, F_" + std::to_string(links_.size() + 1) +
                            " (remove force.axial, or make the link elastic)");
      } else if (auto v = readInput(m.value("axial"), m.path("axial"), m.valueMark("axial"), kAxialUse)) {
        s.inputs.axial_force = v->signal;
      }
    }
  }

  /// `length: {mode: elastic|prescribed, delta: SIGNAL}`.
  void readLength(const MapReader& link, StagedLink& s) {
    const YAML::Node& node = link.value("length");
    if (isPlainScalar(node)) {
      double v = 0;
      if (parseNumber(node.Scalar(), &v) != NumberParse::NotANumber) {
        ctx_.diag.error(link.valueMark("length"), link.path("length"),
                        "expected a map of length settings (mode, delta), found the number " +
                            node.Scalar() + "; the unstretched length is 'rest_length', the "
                            "initial one 'initial.length'");
        s.mode_uncertain = true;
        return;
      }
    }
    MapReader m(ctx_, node, link.path("length"), lengthKeys(),
                "a map of length settings (mode, delta)", link.valueMark("length"));
    if (!m.ok()) {
      s.mode_uncertain = true;
      return;
    }
    if (m.has("mode")) {
      const auto mode = readChoice(ctx_, m.value("mode"), m.path("mode"), m.valueMark("mode"),
                                   {"elastic", "prescribed"});
      if (!mode) {
        s.mode_uncertain = true;
        return;
      }
      s.inputs.length_mode =
          *mode == "prescribed" ? exodyn::LengthMode::Prescribed : exodyn::LengthMode::Elastic;
    }
    const bool prescribed = s.inputs.length_mode == exodyn::LengthMode::Prescribed;
    if (m.has("delta") && !prescribed) {
      ctx_.diag.error(m.keyMark("delta"), m.path("delta"),
                      "delta imposes the length, which needs 'mode: prescribed'; the length of "
                      "an elastic link (the default mode) is a degree of freedom");
      return;
    }
    if (!prescribed) return;
    if (!m.has("delta")) {
      ctx_.diag.error(m.mark(), m.path("delta"),
                      "missing required key 'delta' (the imposed length change delta(t) = l(t) - "
                      "rest_length [m], which mode: prescribed needs)");
      s.mode_uncertain = true;
      return;
    }
    s.delta_path = m.path("delta");
    if (auto v = readInput(m.value("delta"), m.path("delta"), m.valueMark("delta"), kDeltaUse)) {
      s.inputs.delta_length = v->signal;
      s.delta_ok = true;
    }
  }

  /// A finite number at `node`, or an error.
  std::optional<double> readFiniteAt(const YAML::Node& node, const KeyPath& path, SourceMark mark,
                                     const char* unit) {
    const auto v = readNumber(ctx_, node, path, mark, unit);
    if (!v) return std::nullopt;
    if (!std::isfinite(*v)) {
      ctx_.diag.error(mark, path, "must be a finite number, found " + node.Scalar());
      return std::nullopt;
    }
    return v;
  }
  std::optional<double> readFiniteKey(const MapReader& m, const std::string& key, const char* unit) {
    return readFiniteAt(m.value(key), m.path(key), m.valueMark(key), unit);
  }

  /// A signal (docs/config.md, "Signals"): a plain number is a constant; a one-key map names
  /// its kind, {sine: ...}, {table: ...} or, for torques, {pd: ...}. Returned as a Torque
  /// (an open-loop one unless it is a PD motor); callers that take no PD use its signal.
  std::optional<exodyn::Torque> readInput(const YAML::Node& node, const KeyPath& path,
                                          SourceMark mark, const SignalUse& use) {
    if (!node.IsMap()) {
      if (isPlainScalar(node)) {
        double v = 0;
        if (parseNumber(node.Scalar(), &v) != NumberParse::NotANumber) {
          const std::string unit = angleUnit(use.unit, use.angle && degrees());
          const auto c = readFiniteAt(node, path, mark, unit.c_str());
          if (!c) return std::nullopt;
          return exodyn::Torque::open(exodyn::Signal::constant(use.angle ? *c * angle_scale_ : *c));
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
      const auto v = readFiniteKey(pd, key, pd.spec(key).unit);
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
      ref = readInput(pd.value("reference"), pd.path("reference"), pd.valueMark("reference"),
                      kReferenceUse);
    if (!ok || !ref) return std::nullopt;
    return exodyn::Torque::pd(ref->signal, gains[0], gains[1]);
  }

  std::optional<exodyn::Signal> readSine(const MapReader& kind, const SignalUse& use) {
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
      const auto x = readFiniteKey(m, keys[k], unit.c_str());
      if (x)
        v[k] = angle[k] ? *x * angle_scale_ : *x;
      else
        ok = false;
    }
    if (!ok) return std::nullopt;
    return exodyn::Signal::sine(v[0], v[1], v[2], v[3]);
  }

  std::optional<exodyn::Signal> readTable(const MapReader& kind, const SignalUse& use) {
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
      const auto x = readFiniteKey(m, "scale", "");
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
    if (use.angle) scale *= angle_scale_;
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
      ctx_.diag.error(m.valueMark("file"), m.path("file"),
                      "cannot read '" + path + "': " +
                          (S_ISDIR(st.st_mode) ? "Is a directory" : "not a regular file"));
      return std::nullopt;
    }
    if (::stat(path.c_str(), &st) == 0 && st.st_size > kMaxTableFileSize) {
      ctx_.diag.error(m.valueMark("file"), m.path("file"),
                      "cannot read '" + path + "': " + std::to_string(st.st_size) +
                          " bytes, more than a table file may have (" +
                          std::to_string(kMaxTableFileSize) + ")");
      return std::nullopt;
    }
    std::string text, error;
    if (!readTextFile(path, &text, &error)) {
      ctx_.diag.error(m.valueMark("file"), m.path("file"), error);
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

  /// The top-level `simulation:` block (exosim run's settings).
  void readSimulation(const MapReader& root) {
    MapReader m(ctx_, root.value("simulation"), root.path("simulation"), simulationKeys(),
                "a map of simulation settings (t_end, dt_out, method, rtol, atol, ...)",
                root.valueMark("simulation"));
    if (!m.ok()) return;
    SimulationSettings& sim = cfg_.simulation;
    sim.given = true;
    // (key, where, lower bound, bound included, upper bound (exclusive) or none)
    struct Bounded {
      const char* key;
      double* into;
      double lo;
      bool lo_included;
      double hi;  // excluded; +inf for none
    };
    const double inf = std::numeric_limits<double>::infinity();
    const Bounded numbers[] = {
        {"t_end", &sim.t_end, 0.0, false, inf},
        {"dt_out", &sim.dt_out, 0.0, false, inf},
        {"rtol", &sim.rtol, 0.0, false, inf},
        {"max_step", &sim.max_step, 0.0, true, inf},
        {"cos_psi_margin", &sim.cos_psi_margin, 0.0, true, 1.0},
        {"length_margin", &sim.length_margin, 0.0, true, 1.0},
    };
    for (const Bounded& b : numbers) {
      if (!m.has(b.key)) continue;
      const auto v = readFiniteKey(m, b.key, m.spec(b.key).unit);
      if (!v) continue;
      const bool lo_ok = b.lo_included ? *v >= b.lo : *v > b.lo;
      if (!lo_ok || !(*v < b.hi)) {
        std::string range = std::string(b.lo_included ? ">= " : "> ") + shortestDecimal(b.lo);
        if (b.hi < inf) range = "in [" + shortestDecimal(b.lo) + ", " + shortestDecimal(b.hi) + ")";
        const std::string unit = m.spec(b.key).unit;
        ctx_.diag.error(m.valueMark(b.key), m.path(b.key),
                        "must be " + range + (unit.empty() ? "" : " " + unit) + ", found " +
                            m.value(b.key).Scalar());
        continue;
      }
      *b.into = *v;
      if (std::string(b.key) == "t_end") sim.has_t_end = true;
    }
    // The sample count t_end/dt_out must stay an exact integer of a double (and of a long).
    if (sim.has_t_end && !(sim.t_end / sim.dt_out <= 1e15)) {
      const std::string key = m.has("dt_out") ? "dt_out" : "t_end";
      ctx_.diag.error(m.valueMark(key), m.path(key),
                      "t_end / dt_out = " + rounded(sim.t_end / sim.dt_out) +
                          " output samples, more than 1e15");
    }
    if (m.has("method")) {
      const auto c = readChoice(ctx_, m.value("method"), m.path("method"), m.valueMark("method"),
                                {"bdf", "adams"});
      if (c) sim.method = *c == "adams" ? SimulationSettings::Method::Adams : SimulationSettings::Method::BDF;
    }
    if (m.has("max_steps")) {
      const auto v = readFiniteKey(m, "max_steps", "");
      if (v) {
        if (!(*v >= 1) || *v != std::floor(*v) || *v > 9.0e18) {
          ctx_.diag.error(m.valueMark("max_steps"), m.path("max_steps"),
                          "must be a whole number >= 1, found " + m.value("max_steps").Scalar());
        } else {
          sim.max_steps = static_cast<long>(*v);
        }
      }
    }
    if (m.has("atol")) readAtol(m);
  }

  void readAtol(const MapReader& m) {
    SimulationSettings& sim = cfg_.simulation;
    const YAML::Node& node = m.value("atol");
    const KeyPath path = m.path("atol");
    auto positive = [&](const YAML::Node& e, const KeyPath& p, SourceMark mk) -> std::optional<double> {
      const auto v = readFiniteAt(e, p, mk, "");
      if (!v) return std::nullopt;
      if (!(*v > 0)) {
        ctx_.diag.error(mk, p, "must be > 0, found " + e.Scalar());
        return std::nullopt;
      }
      return v;
    };
    if (node.IsSequence()) {
      atol_given_as_list_ = true;
      atol_mark_ = m.valueMark("atol");
      atol_count_ = node.size();
      bool ok = true;
      std::vector<double> values;
      for (std::size_t k = 0; k < node.size(); ++k) {
        const YAML::Node e = node[k];
        const SourceMark mk = e.IsNull() ? m.valueMark("atol") : markOf(e);
        ctx_.marks.set(path.index(k), mk);
        const auto v = positive(e, path.index(k), mk);
        if (v)
          values.push_back(*v);
        else
          ok = false;
      }
      if (ok) sim.atol_vector = values;
      else atol_list_bad_ = true;
      return;
    }
    if (isPlainScalar(node)) {
      double x = 0;
      if (parseNumber(node.Scalar(), &x) != NumberParse::NotANumber) {
        if (const auto v = positive(node, path, m.valueMark("atol"))) sim.atol = *v;
        return;
      }
    }
    ctx_.diag.error(m.valueMark("atol"), path,
                    "expected a number or a list with one number per state component, found " +
                        describe(node));
  }

  /// A list atol has one entry per state component, which depends on the length modes.
  void checkAtolSize() {
    if (!atol_given_as_list_) return;
    for (const StagedLink& s : links_)
      if (!s.is_map || s.mode_uncertain) return;
    if (!links_ok_) return;
    const std::vector<std::string> names = cfg_.stateNames();
    if (names.size() == atol_count_) return;
    std::string list;
    for (std::size_t k = 0; k < names.size(); ++k) list += (k ? ", " : "") + names[k];
    ctx_.diag.error(atol_mark_, KeyPath().key("simulation").key("atol"),
                    "expected " + std::to_string(names.size()) +
                        " entries, one per state component (" + list + "), found " +
                        std::to_string(atol_count_));
    cfg_.simulation.atol_vector.clear();
  }

  /// A prescribed length must stay positive: l0 + delta(t) > 0 (checked exactly for a
  /// constant or a sine, at the knots of a table).
  void checkPrescribed() {
    for (std::size_t i = 0; i < links_.size(); ++i) {
      const StagedLink& s = links_[i];
      if (!s.is_map || !s.delta_ok || s.placeholder.count("rest_length")) continue;
      const exodyn::Signal& d = s.inputs.delta_length;
      double lowest = 0;
      switch (d.kind) {
        case exodyn::Signal::Kind::Constant: lowest = d.offset; break;
        case exodyn::Signal::Kind::Sine: lowest = d.offset - std::abs(d.amplitude); break;
        case exodyn::Signal::Kind::Table:
          lowest = *std::min_element(d.table->values().begin(), d.table->values().end());
          break;
      }
      const double l0 = s.link.rest_length;
      if (std::isfinite(l0) && l0 > 0 && !(l0 + lowest > 0))
        ctx_.diag.error(ctx_.marks.find(s.delta_path), s.delta_path,
                        "the imposed length rest_length + delta(t) must stay > 0 [m]; it falls to " +
                            rounded(l0 + lowest) + " m (rest_length " + shortestDecimal(l0) + " m)");
    }
  }

  void resolveParents() {
    std::map<std::string, int> first;  // a name's first link
    // A link whose name could not be read may be the one meant: then an unknown parent
    // is a consequence of an error already reported, not another one.
    bool names_uncertain = false;
    for (std::size_t i = 0; i < links_.size(); ++i) {
      const StagedLink& s = links_[i];
      if (!s.is_map || s.placeholder.count("name")) {
        names_uncertain = true;
        continue;
      }
      first.emplace(s.link.name, static_cast<int>(i));
    }
    for (std::size_t i = 0; i < links_.size(); ++i) {
      StagedLink& s = links_[i];
      if (!s.parent_given) continue;
      if (s.parent_name == "base") {
        s.link.parent = exodyn::kBase;
        continue;
      }
      auto it = first.find(s.parent_name);
      if (it != first.end()) {
        s.link.parent = it->second;  // a later link or itself: validate() reports it
        continue;
      }
      s.placeholder.insert("parent");
      s.link.parent = exodyn::kBase;
      if (names_uncertain) continue;
      std::vector<std::string> earlier{"base"};
      for (std::size_t j = 0; j < i; ++j) earlier.push_back(links_[j].link.name);
      std::string msg = "unknown link '" + s.parent_name + "'";
      const std::string guess = didYouMean(s.parent_name, earlier);
      if (!guess.empty()) msg += "; did you mean '" + guess + "'?";
      msg += " (a parent is 'base' or the name of an earlier link";
      if (isInteger(s.parent_name)) msg += "; links are referred to by name, not by number";
      msg += ")";
      ctx_.diag.error(s.parent_mark, Config::linkPath(static_cast<int>(i)).key("parent"), msg);
    }
  }

  void build() {
    const int n = static_cast<int>(links_.size());
    for (const StagedLink& s : links_) {
      cfg_.model.addLink(s.link);
      cfg_.names.push_back(s.link.name);
      cfg_.inputs.push_back(s.inputs);
    }
    cfg_.model.setGravity(gravity_);
    cfg_.q = Eigen::VectorXd::Zero(3 * n);
    cfg_.qd = Eigen::VectorXd::Zero(3 * n);
    cfg_.Q = Eigen::VectorXd::Zero(3 * n);
    const exodyn::Model& m = cfg_.model;
    for (int i = 0; i < n; ++i) {
      const StagedLink& s = links_[static_cast<std::size_t>(i)];
      cfg_.q[m.idxPhi(i)] = s.state[kPhi];
      cfg_.q[m.idxPsi(i)] = s.state[kPsi];
      cfg_.q[m.idxLength(i)] = s.length_given ? s.state[kLength] : s.link.rest_length;
      cfg_.qd[m.idxPhi(i)] = s.state[kPhiRate];
      cfg_.qd[m.idxPsi(i)] = s.state[kPsiRate];
      cfg_.qd[m.idxLength(i)] = s.state[kLengthRate];
      if (s.inputs.length_mode == exodyn::LengthMode::Prescribed) {
        double dl = 0, dld = 0, dldd = 0;
        s.inputs.delta_length.eval(0.0, dl, dld, dldd);
        cfg_.q[m.idxLength(i)] = s.link.rest_length + dl;
        cfg_.qd[m.idxLength(i)] = dld;
      }
      // Q at t = 0 (a PD torque, from issue 3 on, depends on the state too).
      const int f = m.idxPhi(i), p = m.idxPsi(i);
      cfg_.Q[f] = s.inputs.torque_phi.value(0.0, cfg_.q[f], cfg_.qd[f]);
      cfg_.Q[p] = s.inputs.torque_psi.value(0.0, cfg_.q[p], cfg_.qd[p]);
      cfg_.Q[m.idxLength(i)] = s.inputs.axial_force.value(0.0);
    }
  }

  /// exodyn::validate(model) does every range and topology check, so that the library and
  /// exosim agree; each issue is located at its key (or at the link, if the key was left
  /// out and defaulted).
  void checkModel() {
    bool any_placeholder = gravity_placeholder_ || !links_ok_;
    for (const StagedLink& s : links_) any_placeholder |= !s.is_map || !s.placeholder.empty();
    const int n = static_cast<int>(links_.size());
    std::size_t gravity_seen = 0;
    for (const exodyn::ModelIssue& issue : exodyn::validate(cfg_.model)) {
      const StagedLink* s =
          issue.link >= 0 && issue.link < n ? &links_[static_cast<std::size_t>(issue.link)] : nullptr;
      if (s && (!s->is_map || s->placeholder.count(issue.field))) continue;
      // The singular-mass-matrix test means nothing when some values are placeholders.
      if (any_placeholder && issue.message.find("singular") != std::string::npos) continue;
      // A missing or malformed `links` is already reported.
      if (!s && issue.field == "links" && !links_ok_) continue;
      KeyPath path;
      const std::string* written = nullptr;
      if (s) {
        path = Config::linkPath(issue.link).key(issue.field);
        auto it = s->text.find(issue.field);
        if (it != s->text.end()) written = &it->second;
      } else if (issue.field == "gravity") {
        path = path.key("gravity");
        // validate() reports the non-finite components in order.
        for (std::size_t k = 0, seen = 0; k < 3; ++k)
          if (!std::isfinite(gravity_[static_cast<Eigen::Index>(k)]) && seen++ == gravity_seen) {
            path = path.index(k);
            written = &gravity_text_[k];
            break;
          }
        ++gravity_seen;
      } else if (!issue.field.empty()) {
        path = path.key(issue.field);
      }
      ctx_.diag.error(cfg_.marks.find(path), path, tidy(issue, written));
    }
  }

  ReadContext& ctx_;
  Config& cfg_;
  std::vector<StagedLink> links_;
  bool links_ok_ = false;  ///< `links` is present and a sequence
  Eigen::Vector3d gravity_{0.0, 0.0, -9.81};
  std::string gravity_text_[3];
  bool gravity_placeholder_ = false;
  double angle_scale_ = 1.0;  ///< `angles: deg` makes it pi/180 (docs/config.md, "Angles in degrees")
  std::string base_dir_;      ///< relative table files are read from here
  bool atol_given_as_list_ = false, atol_list_bad_ = false;
  std::size_t atol_count_ = 0;
  SourceMark atol_mark_;
};

// ---- --set overrides (docs/config.md, "Overrides (--set)") ------------------------------

/// One `--set KEY.PATH=VALUE`, once parsed and applied to the tree.
struct Override {
  int origin = 0;            ///< its 1-based position among the --set options
  KeyPath path;              ///< what it sets
  int value_column = 0;      ///< the 0-based offset of VALUE in the argument
  std::vector<KeyPath> created;  ///< the maps and keys it added to the tree
  /// The mark of the key in the file whose value it replaced (unknown if none): messages
  /// about a null value point at its key, which is then this one.
  SourceMark replaced_key;
};

/// The position of the '=' that ends the key path ('=' inside ["..."] is part of a key).
std::size_t overrideEquals(const std::string& arg) {
  bool quoted = false;
  for (std::size_t i = 0; i < arg.size(); ++i) {
    const char c = arg[i];
    if (quoted) {
      if (c == '\\') ++i;
      else if (c == '"') quoted = false;
    } else if (c == '"') {
      quoted = true;
    } else if (c == '=') {
      return i;
    }
  }
  return std::string::npos;
}

bool startsWith(const KeyPath& path, const KeyPath& prefix) {
  const auto& a = path.segments();
  const auto& b = prefix.segments();
  return a.size() >= b.size() && std::equal(b.begin(), b.end(), a.begin());
}

/// "the config has 3 links (indexes 0..2)" and the like, for an index past the end.
std::string itemsPhrase(const KeyPath& seq, std::size_t size) {
  const bool links = seq == KeyPath().key("links");
  const std::string what = links ? (size == 1 ? " link" : " links") : (size == 1 ? " item" : " items");
  std::string out = (links ? "the config has " : seq.str() + " has ");
  if (size == 0) return out + (links ? "no links" : "no items");
  return out + std::to_string(size) + what + " (indexes 0.." + std::to_string(size - 1) + ")";
}

/// Sets `path` of `root` to `value`. A missing map key is added (a null on the way becomes
/// a map); a sequence is never extended. False, with the failing path and a message, if
/// the path does not fit the tree.
bool setPath(YAML::Node root, const KeyPath& path, const YAML::Node& value, Override& o,
             KeyPath* where, std::string* error) {
  YAML::Node cur = root;
  KeyPath at;
  const auto& segs = path.segments();
  for (std::size_t k = 0; k < segs.size(); ++k) {
    const KeyPath::Segment& seg = segs[k];
    const bool last = k + 1 == segs.size();
    if (seg.is_index) {
      if (!cur.IsSequence()) {
        *where = at;
        *error = "expected a sequence (to set its item [" + std::to_string(seg.index) +
                 "]), found " + describe(cur);
        return false;
      }
      if (seg.index >= cur.size()) {
        *where = at.index(seg.index);
        *error = itemsPhrase(at, cur.size()) + "; --set changes items, it does not add them";
        return false;
      }
      YAML::Node next = cur[seg.index];
      at = at.index(seg.index);
      if (last) {
        next = value;  // Node assignment: replaces the item in the tree
        return true;
      }
      cur.reset(next);
      continue;
    }
    if (cur.IsNull() && !at.isRoot()) {
      cur = YAML::Node(YAML::NodeType::Map);  // replaces the null in the tree
      o.created.push_back(at);
    }
    if (!cur.IsMap()) {
      *where = at;
      *error = "expected a map (to set its key '" + seg.key + "'), found " + describe(cur);
      return false;
    }
    at = at.key(seg.key);
    YAML::Node found;
    bool has = false;
    for (auto it = cur.begin(); it != cur.end(); ++it) {
      const YAML::Node key = it->first;
      if (key.IsScalar() && key.Scalar() == seg.key) {
        found.reset(it->second);
        has = true;
        break;
      }
    }
    if (!has) {
      cur[seg.key] = last ? value : YAML::Node(YAML::NodeType::Map);
      o.created.push_back(at);
      if (last) return true;
      found.reset(cur[seg.key]);
    } else if (last) {
      for (auto it = cur.begin(); it != cur.end(); ++it)
        if (it->first.IsScalar() && it->first.Scalar() == seg.key) {
          o.replaced_key = markOf(it->first);
          break;
        }
      found = value;  // Node assignment: replaces the value in the tree
      return true;
    }
    cur.reset(found);
  }
  return true;
}

/// Parses each --set and applies it to `doc` in order (if `doc` is a map; else only checks
/// them); reports malformed ones into `diag` (located in the argument: `<--set k>:1:COL`).
std::vector<Override> applyOverrides(YAML::Node doc, const std::vector<std::string>& args,
                                     Diagnostics& diag) {
  const bool apply = doc.IsMap();
  std::vector<Override> out;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& arg = args[i];
    const int origin = static_cast<int>(i) + 1;
    auto at = [&](int column) { return SourceMark{1, column, origin}; };
    const std::size_t eq = overrideEquals(arg);
    if (eq == std::string::npos) {
      diag.error(at(1), "", "expected KEY.PATH=VALUE such as links[0].mass=2.5, found '" + arg +
                                "' (no '=')");
      continue;
    }
    std::string why;
    const std::optional<KeyPath> path = KeyPath::parse(arg.substr(0, eq), &why);
    if (!path) {
      diag.error(at(1), "", "bad key path: " + why);
      continue;
    }
    if (path->isRoot()) {
      diag.error(at(1), "", "bad key path: --set changes a value below the root, such as links[0].mass");
      continue;
    }
    const std::string text = arg.substr(eq + 1);
    const int col0 = static_cast<int>(eq) + 1;
    YAML::Node value;
    try {
      bool stuck = false;
      const std::vector<YAML::Mark> starts = documentStarts(text, &stuck);
      if (stuck || starts.size() > 1) {
        diag.error(at(col0 + 1), *path,
                   "the value is not one YAML value (quote it: --set 'key=\"a, b\"')");
        continue;
      }
      value = YAML::Load(text);
    } catch (const YAML::Exception& e) {
      const SourceMark m = markOf(e.mark);
      diag.error(at(col0 + (m.line == 1 ? m.column : 1)), *path,
                 "the value is not valid YAML: " + e.msg);
      continue;
    }
    Override o;
    o.origin = origin;
    o.path = *path;
    o.value_column = col0;
    KeyPath where;
    if (!apply) continue;
    if (!setPath(doc, *path, value, o, &where, &why)) {
      diag.error(at(1), where, why);
      continue;
    }
    out.push_back(o);
  }
  return out;
}

/// The --set (latest first) whose value holds `path`, or nullptr.
const Override* overrideOf(const std::vector<Override>& overrides, const KeyPath& path) {
  for (auto it = overrides.rbegin(); it != overrides.rend(); ++it) {
    if (startsWith(path, it->path)) return &*it;
    for (const KeyPath& c : it->created)
      if (startsWith(path, c)) return &*it;
  }
  return nullptr;
}

/// A mark of a node parsed from a --set value (a position in VALUE, or unknown for a key
/// the override added) as a position in the argument.
SourceMark relocated(const Override& o, SourceMark m) {
  if (!m.known()) return {1, 1, o.origin};
  if (o.replaced_key.known() && m.line == o.replaced_key.line && m.column == o.replaced_key.column)
    return {1, o.value_column + 1, o.origin};
  return {m.line, m.line == 1 ? m.column + o.value_column : m.column, o.origin};
}

/// Points every message and mark about a value that came from a --set at that --set.
void relocateOverrides(const std::vector<Override>& overrides, Diagnostics& diag, SourceMarks& marks) {
  if (overrides.empty()) return;
  for (Diagnostic& d : diag.items()) {
    if (d.mark.origin > 0 || d.path.empty()) continue;
    const std::optional<KeyPath> p = KeyPath::parse(d.path);
    if (!p) continue;
    const Override* o = overrideOf(overrides, *p);
    if (!o) continue;
    if (d.file.empty())
      d.mark = relocated(*o, d.mark);
    else
      d.anchor = relocated(*o, d.anchor);  // a table file named by a --set value
  }
  for (auto& [key, mark] : marks.all()) {
    const std::optional<KeyPath> p = KeyPath::parse(key);
    if (!p) continue;
    if (const Override* o = overrideOf(overrides, *p)) mark = relocated(*o, mark);
  }
  for (const Override& o : overrides)
    for (const KeyPath& c : o.created)
      if (!marks.contains(c)) marks.set(c, {1, 1, o.origin});
}

}  // namespace

LoadResult loadConfig(const std::string& text, const std::string& source, const LoadOptions& options) {
  LoadResult res{std::nullopt, Diagnostics(source)};
  Config cfg;
  cfg.source = source;
  ReadContext ctx{res.diagnostics, cfg.marks};
  YAML::Node doc;
  try {
    bool stuck = false;
    const std::vector<YAML::Mark> starts = documentStarts(text, &stuck);
    if (stuck) {
      res.diagnostics.error(markOf(starts[0]), "",
                            "syntax error: unexpected text (a stray ','? commas separate items "
                            "only inside [...] and {...})");
      return res;
    }
    if (starts.size() > 1)
      res.diagnostics.error(markOf(starts[1]), "",
                            "the file holds more than one YAML document; a config is one "
                            "(remove the '---' separators)");
    doc = YAML::Load(text);  // the first document
  } catch (const YAML::Exception& e) {
    res.diagnostics.error(markOf(e.mark), "", "syntax error: " + e.msg + tabHint(text, e.mark));
    return res;
  }
  if (!doc.IsDefined() || doc.IsNull()) {
    if (res.diagnostics.empty())
      res.diagnostics.error({1, 1}, "", "the config is empty; it needs at least a list of 'links'");
    return res;
  }
  const std::string base_dir =
      !options.base_dir.empty() ? options.base_dir : directoryOf(source == "<stdin>" ? "" : source);
  std::vector<Override> overrides;
  if (!options.overrides.empty()) overrides = applyOverrides(doc, options.overrides, res.diagnostics);
  Loader(ctx, cfg, base_dir).run(doc);
  relocateOverrides(overrides, res.diagnostics, cfg.marks);
  if (res.diagnostics.empty()) res.config = std::move(cfg);
  return res;
}

bool readTextFile(const std::string& path, std::string* text, std::string* error) {
  const bool is_stdin = path == "-";
  const std::string what = is_stdin ? std::string("standard input") : "'" + path + "'";
  errno = 0;
  std::FILE* f = is_stdin ? stdin : std::fopen(path.c_str(), "rb");
  if (!f) {
    *error = "cannot read " + what + ": " + std::strerror(errno);
    return false;
  }
  std::string out;
  char buf[1 << 16];
  std::size_t k = 0;
  while ((k = std::fread(buf, 1, sizeof buf, f)) > 0) out.append(buf, k);
  const bool failed = std::ferror(f) != 0;
  const int err = errno;
  if (!is_stdin) std::fclose(f);
  if (failed) {
    *error = "cannot read " + what + ": " + std::strerror(err ? err : EIO);
    return false;
  }
  *text = std::move(out);
  return true;
}

}  // namespace exosim
