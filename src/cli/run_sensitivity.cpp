// exosim — `exosim run --sensitivity KEY` (run_sensitivity.hpp).
#include "run_sensitivity.hpp"

#include <cmath>

#include <exodyn/names.hpp>

#include "json.hpp"
#include "key_path.hpp"

namespace exosim {

namespace {

using Par = exodyn::sim::SensitivityParameter;
constexpr double kDegree = 3.14159265358979323846 / 180.0;

const char* const kSupported =
    "links[i].{mass, inertia, com_ratio, rest_length, stiffness, damping}, "
    "links[i].force.{phi, psi, axial}.sine.{offset, amplitude, omega, phase}, "
    "links[i].force.{phi, psi}.pd.{kp, kd}, links[i].force.{phi, psi}.pd.reference.sine.{offset, amplitude, "
    "omega, phase}, links[i].length.delta.sine.{offset, amplitude, omega, phase}, "
    "links[i].joint.motor.sine.{offset, amplitude, omega, phase} (a hinge; links[i].joint.motor[k]... for the "
    "axis k of a universal joint), links[i].joint.motor.pd.{kp, kd}, "
    "links[i].joint.motor.pd.reference.sine.{offset, amplitude, omega, phase}, "
    "links[i].initial.{phi, psi, length, phi_rate, psi_rate, length_rate}";

std::optional<Par::Field> sineField(const std::string& k) {
  if (k == "offset") return Par::Field::Offset;
  if (k == "amplitude") return Par::Field::Amplitude;
  if (k == "omega") return Par::Field::Omega;
  if (k == "phase") return Par::Field::Phase;
  return std::nullopt;
}

}  // namespace

std::optional<SensitivityKey> sensitivityKey(const Config& cfg, const std::string& key, std::string* error) {
  std::string why;
  const std::optional<KeyPath> path = KeyPath::parse(key, &why);
  auto fail = [&](const std::string& msg) -> std::optional<SensitivityKey> {
    *error = key + ": " + msg;
    return std::nullopt;
  };
  if (!path) return fail(why);
  const std::vector<KeyPath::Segment>& s = path->segments();
  auto isKey = [&](std::size_t k, const char* name) { return k < s.size() && !s[k].is_index && s[k].key == name; };
  const std::string supported = std::string("not a parameter of a sensitivity run; supported: ") + kSupported;
  // A table's values are inputs of the run, not parameters (docs/config.md, "Sensitivities").
  for (const KeyPath::Segment& seg : s)
    if (!seg.is_index && seg.key == "table")
      return fail("a table's values are inputs of the run, not parameters of a sensitivity run; supported: " +
                  std::string(kSupported));
  if (!(isKey(0, "links") && s.size() >= 3 && s[1].is_index && !s[2].is_index)) return fail(supported);
  const int n = cfg.nlinks();
  if (s[1].index >= static_cast<std::size_t>(n))
    return fail(n == 1 ? std::string("the config has 1 link (links[0])")
                       : "the config has " + std::to_string(n) + " links (links[0] to links[" + std::to_string(n - 1) + "])");
  const int i = static_cast<int>(s[1].index);
  const exodyn::Model& m = cfg.model;
  SensitivityKey out;
  const std::string& k2 = s[2].key;
  if (s.size() == 3) {
    const char* const names[] = {"mass", "inertia", "com_ratio", "rest_length", "stiffness", "damping"};
    for (int p = 0; p < exodyn::rules::kLinkParameters; ++p)
      if (k2 == names[p]) {
        out.parameter = Par::linkParameter(i, static_cast<exodyn::rules::LinkParameter>(p), key);
        return out;
      }
    return fail(supported);
  }
  const double angle = cfg.angles_in_degrees ? kDegree : 1.0;
  if (k2 == "initial" && s.size() == 4 && !s[3].is_index) {
    const std::string& c = s[3].key;
    const bool rate = c.size() > 5 && c.compare(c.size() - 5, 5, "_rate") == 0;
    const std::string base = rate ? c.substr(0, c.size() - 5) : c;
    int row = -1;
    if (base == "phi") row = m.idxPhi(i);
    if (base == "psi") row = m.idxPsi(i);
    if (base == "length") row = m.idxLength(i);
    if (row < 0) return fail(supported);
    out.parameter = Par::initial(row, rate, key);
    if (base != "length") out.scale = angle;
    return out;
  }
  // A signal: force.{phi,psi,axial}.sine.F, force.{phi,psi}.pd.{kp,kd},
  // force.{phi,psi}.pd.reference.sine.F, length.delta.sine.F, and the joint motors'
  // joint.motor[.k].{sine.F, pd.kp, pd.kd, pd.reference.sine.F}.
  std::optional<Par::Input> input;
  std::size_t at = 4;
  if (k2 == "force" && s.size() >= 5 && !s[3].is_index) {
    if (s[3].key == "phi") input = Par::Input::TorquePhi;
    if (s[3].key == "psi") input = Par::Input::TorquePsi;
    if (s[3].key == "axial") input = Par::Input::AxialForce;
  } else if (k2 == "length" && isKey(3, "delta")) {
    input = Par::Input::DeltaLength;
  } else if (k2 == "joint" && isKey(3, "motor")) {
    // A hinge has one motor (joint.motor), a universal joint a list of two (joint.motor[k]).
    const bool hinge = cfg.joints.joint(i).kind == exodyn::JointKind::Hinge;
    const bool indexed = s.size() > 4 && s[4].is_index;
    if (hinge && indexed) return fail("the link's joint is a hinge: its one motor is joint.motor, not a list");
    if (!hinge && !indexed)
      return fail("the link's joint has two axes: name the motor by its axis, joint.motor[0] or joint.motor[1]");
    if (indexed && s[4].index > 1) return fail("a joint has motors on axes 0 and 1 only");
    input = indexed && s[4].index == 1 ? Par::Input::JointMotor2 : Par::Input::JointMotor1;
    at = indexed ? 5 : 4;
  }
  if (!input) return fail(supported);
  const bool motor = *input == Par::Input::JointMotor1 || *input == Par::Input::JointMotor2;
  const bool torque = *input == Par::Input::TorquePhi || *input == Par::Input::TorquePsi || motor;
  bool reference = false;
  if (torque && isKey(at, "pd")) {
    if (s.size() == at + 2 && (isKey(at + 1, "kp") || isKey(at + 1, "kd"))) {
      out.parameter = Par::signal(i, *input, isKey(at + 1, "kp") ? Par::Field::Kp : Par::Field::Kd, key);
      return out;
    }
    if (!isKey(at + 1, "reference")) return fail(supported);
    reference = true;
    at += 2;
  }
  if (!(isKey(at, "sine") && s.size() == at + 2 && !s[at + 1].is_index)) return fail(supported);
  const std::optional<Par::Field> f = sineField(s[at + 1].key);
  if (!f) return fail(supported);
  out.parameter = Par::signal(i, *input, *f, key);
  // Under `angles: deg` the phase is in degrees, and so are a PD reference's offset and
  // amplitude (docs/config.md, "Angles in degrees").
  if (*f == Par::Field::Phase || (reference && (*f == Par::Field::Offset || *f == Par::Field::Amplitude)))
    out.scale = angle;
  // The key must name what the config has: a PD reference under pd, an open-loop sine else.
  const exodyn::LinkInputs& in = cfg.inputs[static_cast<std::size_t>(i)];
  if (torque) {
    const exodyn::Torque& t = *input == Par::Input::TorquePhi   ? in.torque_phi
                              : *input == Par::Input::TorquePsi ? in.torque_psi
                              : *input == Par::Input::JointMotor1 ? in.joint_motor[0]
                                                                  : in.joint_motor[1];
    if (reference != (t.kind == exodyn::Torque::Kind::PD))
      return fail(reference ? "the torque is not a PD motor" : "the torque is a PD motor: name its reference (" +
                                                                   key.substr(0, key.rfind(".sine")) + ".pd.reference.sine...)");
  }
  return out;
}

std::vector<std::string> sensitivityColumns(const Config& cfg, const std::vector<SensitivityKey>& keys) {
  std::vector<std::string> cols;
  const std::vector<std::string> coords = exodyn::coordinateNames(cfg.nlinks());
  for (const SensitivityKey& k : keys) {
    for (const std::string& c : coords) cols.push_back("d(" + c + ")/d(" + k.parameter.name + ")");
    for (const std::string& c : coords) cols.push_back("d(" + exodyn::rateName(c) + ")/d(" + k.parameter.name + ")");
  }
  return cols;
}

void appendSensitivityValues(const exodyn::sim::Sensitivity& s, const std::vector<SensitivityKey>& keys,
                             std::vector<double>& v) {
  for (std::size_t j = 0; j < keys.size(); ++j) {
    const Eigen::Index c = static_cast<Eigen::Index>(j);
    for (Eigen::Index r = 0; r < s.dq().rows(); ++r) v.push_back(s.dq()(r, c) * keys[j].scale);
    for (Eigen::Index r = 0; r < s.dqd().rows(); ++r) v.push_back(s.dqd()(r, c) * keys[j].scale);
  }
}

namespace {
std::string arrayOrNull(const std::vector<double>& v) {
  std::string out = "[";
  for (std::size_t k = 0; k < v.size(); ++k)
    out += std::string(k ? ", " : "") + (std::isfinite(v[k]) ? JsonWriter::number(v[k]) : "null");
  return out + "]";
}
}  // namespace

std::string sensitivitySummaryJson(const Config& cfg, const exodyn::sim::Sensitivity& s,
                                   const std::vector<SensitivityKey>& keys,
                                   const std::vector<exodyn::sim::Actuator>& actuators,
                                   const Eigen::MatrixXd& final_dq, const Eigen::MatrixXd& final_dqd) {
  const std::size_t np = keys.size();
  auto scaled = [&](auto get) {
    std::vector<double> v(np);
    for (std::size_t j = 0; j < np; ++j) v[j] = get(static_cast<Eigen::Index>(j)) * keys[j].scale;
    return arrayOrNull(v);
  };
  std::vector<std::string> names;
  for (const SensitivityKey& k : keys) names.push_back(k.parameter.name);
  std::string acts = "[";
  for (std::size_t a = 0; a < actuators.size(); ++a) {
    const Eigen::Index r = static_cast<Eigen::Index>(a);
    acts += std::string(a ? "," : "") + "\n      {\"name\": " + JsonWriter::string(actuators[a].name) +
            ", \"positive_work\": " + scaled([&](Eigen::Index j) { return s.dPositiveWork()(r, j); }) +
            ", \"negative_work\": " + scaled([&](Eigen::Index j) { return s.dNegativeWork()(r, j); }) + "}";
  }
  acts += actuators.empty() ? "]" : "\n    ]";
  std::string fin = "{";
  const std::vector<std::string> coords = exodyn::coordinateNames(cfg.nlinks());
  bool first = true;
  for (int pass = 0; pass < 2; ++pass)
    for (std::size_t c = 0; c < coords.size(); ++c) {
      const Eigen::MatrixXd& M = pass ? final_dqd : final_dq;
      const Eigen::Index r = static_cast<Eigen::Index>(c);
      fin += std::string(first ? "" : ",") + "\n      " +
             JsonWriter::string(pass ? exodyn::rateName(coords[c]) : coords[c]) + ": " +
             scaled([&](Eigen::Index j) { return M.size() ? M(r, j) : std::nan(""); });
      first = false;
    }
  fin += "\n    }";
  std::string out = "{\n    \"parameters\": " + JsonWriter::array(names) + ",\n    \"work_in\": " +
                    scaled([&](Eigen::Index j) { return s.dWorkIn()[j]; }) + ",\n    \"actuators\": " + acts +
                    ",\n    \"final_state\": " + fin + "\n  }";
  return out;
}

}  // namespace exosim
