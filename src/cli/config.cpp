#include "config.hpp"

#include <yaml-cpp/eventhandler.h>
#include <yaml-cpp/yaml.h>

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

namespace exosim {

// ---------------------------------------------------------------------------------------
// The key tables: the one place that lists the keys of every map of the config
// (docs/config.md follows this order). Issue 3 adds the top-level `simulation` block
// and a link's length mode here; issue 4 adds `angles`.

const KeyTable& rootKeys() {
  static const KeyTable t = {
      {"schema_version", Need::Optional, "", "the version of the config format, 1"},
      {"gravity", Need::Optional, "[m/s^2]", "the gravity vector"},
      {"links", Need::Required, "", "the list of links"},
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
};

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
  Loader(ReadContext& ctx, Config& cfg) : ctx_(ctx), cfg_(cfg) {}

  void run(const YAML::Node& doc) {
    MapReader root(ctx_, doc, KeyPath(), rootKeys(),
                   "a map of top-level keys (schema_version, gravity, links)", {1, 1});
    if (!root.ok()) return;
    if (root.has("schema_version")) readSchemaVersion(root);
    if (root.has("gravity")) readGravity(root);
    if (root.has("links")) readLinks(root.value("links"), root.path("links"), root.valueMark("links"));
    resolveParents();
    build();
    checkModel();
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

  /// A finite number, or an error; for the state and the forces, which exodyn::validate
  /// does not see.
  std::optional<double> readFinite(const MapReader& m, const std::string& key) {
    const auto v = readNumber(ctx_, m, key);
    if (!v) return std::nullopt;
    if (!std::isfinite(*v)) {
      ctx_.diag.error(m.valueMark(key), m.path(key),
                      "must be a finite number, found " + m.value(key).Scalar());
      return std::nullopt;
    }
    return v;
  }

  void readInitial(const MapReader& link, StagedLink& s) {
    MapReader m(ctx_, link.value("initial"), link.path("initial"), initialKeys(),
                "a map of initial values (phi, psi, length, phi_rate, psi_rate, length_rate)",
                link.valueMark("initial"));
    if (!m.ok()) return;
    for (int j = 0; j < kStateSize; ++j) {
      const std::string key = kStateKeys[j];
      if (!m.has(key)) continue;
      const auto v = readFinite(m, key);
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
    if (auto v = readSignal(m, "phi")) s.inputs.torque_phi = exodyn::Torque::open(*v);
    if (auto v = readSignal(m, "psi")) s.inputs.torque_psi = exodyn::Torque::open(*v);
    if (auto v = readSignal(m, "axial")) s.inputs.axial_force = *v;
  }

  /// A plain number is a constant signal. Issue 3: a map here selects another kind
  /// (sine, table; PD for the torques), read by its own key table.
  std::optional<exodyn::Signal> readSignal(const MapReader& m, const std::string& key) {
    if (!m.has(key)) return std::nullopt;
    const auto v = readFinite(m, key);
    if (!v) return std::nullopt;
    return exodyn::Signal::constant(*v);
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
  double angle_scale_ = 1.0;  ///< issue 4: `angles: deg` makes it pi/180
};

}  // namespace

LoadResult loadConfig(const std::string& text, const std::string& source, const LoadOptions&) {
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
  Loader(ctx, cfg).run(doc);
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
