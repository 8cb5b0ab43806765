// exosim — the config document read into a Config: the root keys, gravity, the links
// (parameters, parents, length modes, initial state, forces) and the model checks
// (docs/config.md). Signals and the simulation block have their own readers (loader.hpp).
#include <algorithm>
#include <cmath>
#include <map>
#include <set>

#include <exodyn/joints.hpp>
#include <exodyn/names.hpp>
#include <exodyn/sim/system.hpp>
#include <exodyn/validate.hpp>

#include "json.hpp"
#include "loader.hpp"

namespace exosim {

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
  exodyn::Joint joint;    ///< `joint` (the chart joint by default)
  bool joint_given = false;
  bool motor_declared[2] = {false, false};
  bool torque_declared[2] = {false, false};  ///< force.phi, force.psi
  bool axial_declared = false;               ///< force.axial
  JointAngleInit angles;  ///< initial.theta, initial.theta_rate
  SourceMark angle_key_mark;  ///< initial.phi/psi/phi_rate/psi_rate: the first given
  KeyPath angle_key_path;
};

/// "schema_version, angles, ...": the keys of a table, in its order (from the schema, so
/// that a new key is named too).
std::string keyList(const KeyTable& keys) {
  std::string out;
  for (const KeySpec& k : keys) out += (out.empty() ? "" : ", ") + std::string(k.name);
  return out;
}

bool isInteger(const std::string& s) {
  if (s.empty()) return false;
  for (std::size_t i = (s[0] == '-' || s[0] == '+') ? 1 : 0; i < s.size(); ++i)
    if (s[i] < '0' || s[i] > '9') return false;
  return s.size() > 1 || (s[0] != '-' && s[0] != '+');
}

class Loader {
 public:
  Loader(ReadContext& ctx, Config& cfg, const std::string& base_dir)
      : ctx_(ctx), cfg_(cfg), signals_(ctx, cfg, base_dir) {}

  void run(const YAML::Node& doc) {
    MapReader root(ctx_, doc, KeyPath(), rootKeys(), "a map of top-level keys (" + keyList(rootKeys()) + ")", {1, 1});
    if (!root.ok()) return;
    if (root.has("schema_version")) readSchemaVersion(root);
    if (root.has("angles")) readAngles(root);  // before the links, whose angles it scales
    if (root.has("gravity")) readGravity(root);
    if (root.has("chart")) readChart(ctx_, root, cfg_);
    if (root.has("links")) readLinks(root.value("links"), root.path("links"), root.valueMark("links"));
    if (root.has("external_forces")) external_ = readExternalForces(ctx_, signals_, root);
    if (root.has("simulation")) readSimulationBlock(ctx_, root, cfg_, &atol_);
    resolveParents();
    resolveExternalForces();
    checkAngleKeys();
    build();
    checkModel();
    checkPrescribed();
    if (modesKnown()) checkAtolSize(ctx_, cfg_, atol_);
    if (ctx_.diag.empty()) finishJointSpace();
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
    if (c && *c == "deg") cfg_.angles_in_degrees = true;
  }
  bool degrees() const { return cfg_.angles_in_degrees; }
  double angleScale() const { return degrees() ? kDegree : 1.0; }

  /// Every link's length mode is known (they decide the state components).
  bool modesKnown() const {
    if (!links_ok_) return false;
    for (const StagedLink& s : links_)
      if (!s.is_map || s.mode_uncertain) return false;
    return true;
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
    if (r.has("length")) readLength(r, s);
    if (r.has("joint")) {
      s.joint_given = true;
      if (auto j = readJoint(ctx_, signals_, r, &s.inputs, s.motor_declared)) s.joint = *j;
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

  void readInitial(const MapReader& link, StagedLink& s) {
    MapReader m(ctx_, link.value("initial"), link.path("initial"), initialKeys(),
                "a map of initial values (phi, psi, length, phi_rate, psi_rate, length_rate)",
                link.valueMark("initial"));
    if (!m.ok()) return;
    readJointAngleInit(ctx_, m, degrees(), s.joint.kind == exodyn::JointKind::Hinge, &s.angles);
    const bool prescribed = exodyn::lengthImposed(s.inputs.length_mode);
    const bool rigid = s.inputs.length_mode == exodyn::LengthMode::Rigid;
    for (int j = 0; j < kStateSize; ++j) {
      const std::string key = kStateKeys[j];
      if (!m.has(key)) continue;
      if (kIsAngle[j] && !s.angle_key_mark.known()) {
        s.angle_key_mark = m.keyMark(key);
        s.angle_key_path = m.path(key);
      }
      if (prescribed && (j == kLength || j == kLengthRate)) {
        ctx_.diag.error(m.keyMark(key), m.path(key),
                        rigid ? std::string("the length of a rigid link is rest_length at all times: remove initial.") + key
                        : j == kLength
                            ? "the length of a prescribed link is imposed, rest_length + delta(t): "
                              "its initial length is rest_length + delta(0); remove initial.length"
                            : "the length of a prescribed link is imposed, rest_length + delta(t): "
                              "its initial length rate is delta'(0); remove initial.length_rate");
        continue;
      }
      const std::string unit = angleUnit(m.spec(key).unit, kIsAngle[j] && degrees());
      const auto v = readFiniteNumber(ctx_, m, key, unit.c_str());
      if (!v) continue;
      if (j == kLength && !(*v > 0)) {
        ctx_.diag.error(m.valueMark(key), m.path(key),
                        "must be > 0 [m], found " + m.value(key).Scalar());
        continue;
      }
      s.state[j] = kIsAngle[j] ? *v * angleScale() : *v;
      if (j == kLength) s.length_given = true;
    }
  }

  void readForce(const MapReader& link, StagedLink& s) {
    MapReader m(ctx_, link.value("force"), link.path("force"), forceKeys(),
                "a map of generalized forces (phi, psi, axial)", link.valueMark("force"));
    if (!m.ok()) return;
    if (m.has("phi"))
      if (auto v = signals_.read(m.value("phi"), m.path("phi"), m.valueMark("phi"), kTorqueUse)) {
        s.inputs.torque_phi = *v;
        s.torque_declared[0] = !v->isZero();  // as in exosim run: a torque of 0 is no actuator
      }
    if (m.has("psi"))
      if (auto v = signals_.read(m.value("psi"), m.path("psi"), m.valueMark("psi"), kTorqueUse)) {
        s.inputs.torque_psi = *v;
        s.torque_declared[1] = !v->isZero();
      }
    if (m.has("axial")) {
      if (exodyn::lengthImposed(s.inputs.length_mode)) {
        ctx_.diag.error(m.keyMark("axial"), m.path("axial"),
                        std::string("the length of a ") +
                        (s.inputs.length_mode == exodyn::LengthMode::Rigid ? "rigid" : "prescribed") +
                        " link is imposed: its axial force is an "
                        "output, " + exodyn::lengthForceName(static_cast<int>(links_.size())) +
                            " (remove force.axial, or make the link elastic)");
      } else if (auto v = signals_.read(m.value("axial"), m.path("axial"), m.valueMark("axial"), kAxialUse)) {
        s.inputs.axial_force = v->signal;
        s.axial_declared = !v->signal.isZero();
      }
    }
  }

  /// `length: {mode: elastic|prescribed|rigid, delta: SIGNAL}`.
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
                                   {"elastic", "prescribed", "rigid"});
      if (!mode) {
        s.mode_uncertain = true;
        return;
      }
      s.inputs.length_mode = *mode == "prescribed" ? exodyn::LengthMode::Prescribed
                             : *mode == "rigid"    ? exodyn::LengthMode::Rigid
                                                   : exodyn::LengthMode::Elastic;
    }
    const bool prescribed = s.inputs.length_mode == exodyn::LengthMode::Prescribed;
    if (m.has("delta") && s.inputs.length_mode == exodyn::LengthMode::Rigid) {
      ctx_.diag.error(m.keyMark("delta"), m.path("delta"),
                      "a rigid link keeps l = rest_length: delta(t) needs 'mode: prescribed'");
      return;
    }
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
    if (auto v = signals_.read(m.value("delta"), m.path("delta"), m.valueMark("delta"), kDeltaUse)) {
      s.inputs.delta_length = v->signal;
      s.delta_ok = true;
    }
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
    std::vector<exodyn::Link> links;  // added at once: O(n) (Model::addLinks)
    links.reserve(links_.size());
    for (const StagedLink& s : links_) {
      links.push_back(s.link);
      cfg_.names.push_back(s.link.name);
      cfg_.inputs.push_back(s.inputs);
    }
    cfg_.model.addLinks(links);
    cfg_.model.setGravity(cfg_.chart * gravity_);  // the chart's frame (docs/config.md, `chart`)
    cfg_.joints = exodyn::Joints(n);
    cfg_.joints.setBaseFrame(cfg_.chart);  // the roots' axes are in the user's world
    for (int i = 0; i < n; ++i) {
      const StagedLink& s = links_[static_cast<std::size_t>(i)];
      cfg_.joints.setJoint(i, s.joint);
      cfg_.joints_given |= s.joint_given;
    }
    // The actuators `exosim inverse` solves for, in exosim run's column order.
    using A = exodyn::MotionActuator;
    for (int i = 0; i < n; ++i) {
      const StagedLink& s = links_[static_cast<std::size_t>(i)];
      if (s.torque_declared[0]) cfg_.actuators.push_back({A::Kind::TorquePhi, i, 0});
      if (s.torque_declared[1]) cfg_.actuators.push_back({A::Kind::TorquePsi, i, 0});
      if (exodyn::lengthImposed(s.inputs.length_mode))  // rigid: a prescribed delta = 0
        cfg_.actuators.push_back({A::Kind::PrescribedLength, i, 0});
      else if (s.axial_declared)
        cfg_.actuators.push_back({A::Kind::AxialForce, i, 0});
    }
    for (int i = 0; i < n; ++i)
      for (int k = 0; k < 2; ++k)
        if (links_[static_cast<std::size_t>(i)].motor_declared[k]) cfg_.actuators.push_back({A::Kind::JointMotor, i, k});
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
      if (exodyn::lengthImposed(s.inputs.length_mode)) {  // rigid: delta = 0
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

  /// The links named by `external_forces`, resolved like parents (any link, by name).
  void resolveExternalForces() {
    for (StagedExternalForce& e : external_) {
      if (!e.ok) continue;
      int found = -1;
      for (std::size_t i = 0; i < links_.size() && found < 0; ++i)
        if (links_[i].is_map && links_[i].link.name == e.link_name) found = static_cast<int>(i);
      if (found < 0) {
        std::vector<std::string> names;
        for (const StagedLink& s : links_) names.push_back(s.link.name);
        std::string msg = "unknown link '" + e.link_name + "'";
        const std::string guess = didYouMean(e.link_name, names);
        if (!guess.empty()) msg += "; did you mean '" + guess + "'?";
        ctx_.diag.error(e.link_mark, e.link_path, msg + " (an external force acts on a link named in 'links')");
        e.ok = false;
        continue;
      }
      e.force.link = found;
      e.force.frame = cfg_.chart;  // components in the user's world: F_chart = C F_world
      cfg_.external_forces.push_back(e.force);
    }
  }

  /// Initial angles are given one way in a config: as phi, psi (the chart's) or as theta
  /// (joint angles) on every link.
  void checkAngleKeys() {
    const StagedLink* first = nullptr;
    for (const StagedLink& s : links_)
      if (s.is_map && (s.angles.theta_given || s.angles.rate_given) && !first) first = &s;
    cfg_.initial_in_joint_angles = first != nullptr;
    if (!first) return;
    for (const StagedLink& s : links_)
      if (s.is_map && s.angle_key_mark.known())
        ctx_.diag.error(s.angle_key_mark, s.angle_key_path,
                        "the initial angles of this config are joint angles (" + first->angles.path.str() +
                            "): give this link's as initial.theta and theta_rate too, not as phi, psi");
  }

  /// With no error: the joint-angle initial state (B1 forward, configurationFromJointAngles)
  /// and Q at t = 0 with the joint motors and external forces (the simulator's own sum).
  void finishJointSpace() {
    const exodyn::Model& m = cfg_.model;
    const int n = m.nlinks();
    if (cfg_.initial_in_joint_angles) {
      Eigen::Matrix2Xd theta(2, n), rate(2, n);
      for (int i = 0; i < n; ++i)
        for (int k = 0; k < 2; ++k) {
          theta(k, i) = links_[static_cast<std::size_t>(i)].angles.theta[k];
          rate(k, i) = links_[static_cast<std::size_t>(i)].angles.rate[k];
        }
      exodyn::JointData jd(m);
      exodyn::configurationFromJointAngles(m, cfg_.joints, jd, theta, rate, cfg_.q, cfg_.qd);
      for (int i = 0; i < n; ++i) {
        const double c = std::cos(cfg_.q[m.idxPsi(i)]);
        if (std::abs(c) >= 1e-6) continue;
        const StagedLink& s = links_[static_cast<std::size_t>(i)];
        ctx_.diag.error(s.angles.mark, s.angles.path,
                        "these joint angles put " + cfg_.linkLabel(i) +
                            " on the angle chart's pole (|cos psi| = " + rounded(std::abs(c)) +
                            "), where phi, psi are singular: choose a chart whose pole the links do not point "
                            "along, e.g. chart: {pole: -y, azimuth_zero: -z} for legs hanging down a z-up world "
                            "(docs/config.md, \"The angle chart\")");
        return;
      }
    }
    bool motors = !cfg_.external_forces.empty();
    for (const exodyn::LinkInputs& in : cfg_.inputs) motors |= !in.joint_motor[0].isZero() || !in.joint_motor[1].isZero();
    if (!motors) return;
    exodyn::sim::SimulationSystem sys(m, cfg_.inputs, cfg_.joints, cfg_.external_forces);
    Eigen::VectorXd y(sys.nstate()), ydot(sys.nstate());
    sys.packState(cfg_.q, cfg_.qd, y.data());
    sys.rhs(0.0, y.data(), ydot.data());  // Q is set before the solve, whatever its outcome
    for (int i = 0; i < n; ++i) {  // a prescribed row: the inputs' share (the length's force is an output)
      cfg_.Q[m.idxPhi(i)] = sys.Q()[m.idxPhi(i)];
      cfg_.Q[m.idxPsi(i)] = sys.Q()[m.idxPsi(i)];
      cfg_.Q[m.idxLength(i)] = sys.Q()[m.idxLength(i)];
    }
  }

  /// exodyn::validate(model) does every range and topology check, so that the library and
  /// exosim agree; each issue is located at its key (or at the link, if the key was left
  /// out and defaulted).
  void checkModel() {
    bool any_placeholder = gravity_placeholder_ || !links_ok_;
    for (const StagedLink& s : links_) any_placeholder |= !s.is_map || !s.placeholder.empty();
    const int n = static_cast<int>(links_.size());
    for (const exodyn::ModelIssue& issue : exodyn::validate(cfg_.model)) {
      const StagedLink* s =
          issue.link >= 0 && issue.link < n ? &links_[static_cast<std::size_t>(issue.link)] : nullptr;
      if (s && (!s->is_map || s->placeholder.count(issue.field))) continue;
      // The singular-mass-matrix test means nothing when some values are placeholders.
      if (any_placeholder && issue.kind == exodyn::ModelIssue::Kind::Singular) continue;
      // A missing or malformed `links` is already reported.
      if (!s && issue.field == "links" && !links_ok_) continue;
      KeyPath path;
      const std::string* written = nullptr;
      if (s) {
        path = Config::linkPath(issue.link).key(issue.field);
        auto it = s->text.find(issue.field);
        if (it != s->text.end()) written = &it->second;
      } else if (!issue.field.empty()) {
        path = path.key(issue.field);
        if (issue.field == "gravity" && issue.component >= 0) {
          path = path.index(static_cast<std::size_t>(issue.component));
          written = &gravity_text_[issue.component];
        }
      }
      ctx_.diag.error(cfg_.marks.find(path), path, message(issue, written));
    }
  }

  /// A validate() issue in the CLI's form: the key path already names the field, so
  /// "mass must be > 0 [kg], found -1" becomes "must be > 0 [kg], found -1"; and the found
  /// value is shown as written in the file when it is the same number.
  static std::string message(const exodyn::ModelIssue& issue, const std::string* written) {
    if (issue.constraint.empty()) return issue.message;
    double v = 0;
    const bool as_written = written && issue.has_value &&
                            parseNumber(*written, &v) == NumberParse::Ok &&
                            (v == issue.value || (std::isnan(v) && std::isnan(issue.value)));
    return issue.requirement() + ", found " + (as_written ? *written : issue.found);
  }

  ReadContext& ctx_;
  Config& cfg_;
  std::vector<StagedLink> links_;
  bool links_ok_ = false;  ///< `links` is present and a sequence
  Eigen::Vector3d gravity_{0.0, 0.0, -9.81};
  std::string gravity_text_[3];
  bool gravity_placeholder_ = false;
  SignalReader signals_;
  AtolList atol_;
  std::vector<StagedExternalForce> external_;
};

}  // namespace

void readConfigDocument(ReadContext& ctx, Config& cfg, const std::string& base_dir,
                        const YAML::Node& doc) {
  Loader(ctx, cfg, base_dir).run(doc);
}

}  // namespace exosim
