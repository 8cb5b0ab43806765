#include "eval.hpp"

#include <cmath>

#include <exodyn/dynamics.hpp>
#include <exodyn/energy.hpp>

#include "json.hpp"

namespace exosim {

namespace {

/// |cos psi| below this counts as vertical: psi = pi/2 in double gives 6.1e-17.
constexpr double kVerticalCos = 1e-10;

/// The first non-finite entry of `v`, as "name[k]" / "name[r][c]", or "".
std::string firstNonFinite(const std::string& name, const Eigen::MatrixXd& v) {
  for (Eigen::Index r = 0; r < v.rows(); ++r)
    for (Eigen::Index c = 0; c < v.cols(); ++c)
      if (!std::isfinite(v(r, c))) {
        std::string at = name + "[" + std::to_string(r) + "]";
        if (v.cols() > 1) at += "[" + std::to_string(c) + "]";
        return at + " = " + shortestDecimal(v(r, c));
      }
  return "";
}

}  // namespace

std::optional<EvalResult> evaluate(const Config& config, Diagnostics& diag) {
  const exodyn::Model& model = config.model;
  const int n = model.nlinks();
  const KeyPath links = KeyPath().key("links");

  bool vertical = false;
  for (int i = 0; i < n; ++i) {
    const double psi = config.q[model.idxPsi(i)];
    if (std::abs(std::cos(psi)) < kVerticalCos) {
      const KeyPath p = Config::linkPath(i).key("initial").key("psi");
      diag.error(config.marks.find(p), p,
                 "psi = " + shortestDecimal(psi) + " puts " + config.linkLabel(i) +
                     " vertical (cos psi = " + shortestDecimal(std::cos(psi)) +
                     "), where its azimuth phi is undefined and the mass matrix is singular; "
                     "start it away from psi = +-pi/2");
      vertical = true;
    }
  }
  if (vertical) return std::nullopt;

  EvalResult r;
  r.n = n;
  r.coordinates = config.coordinateNames();
  r.q = config.q;
  r.qd = config.qd;
  r.Q = config.Q;
  exodyn::Data data(model);
  exodyn::computeAllTerms(model, data, config.q, config.qd);  // the frames once, every term
  r.M = data.M;
  r.coriolis = data.coriolis;
  r.gravity = data.gravity;
  r.elastic = data.elastic;
  r.damping = data.damping;
  r.qdd = exodyn::forwardDynamics(model, data, config.q, config.qd, config.Q);
  if (data.llt.info() != Eigen::Success) {
    diag.error(config.marks.find(links), links,
               "the mass matrix is not positive definite at the initial state, so the "
               "accelerations are undefined");
    return std::nullopt;
  }
  r.kinetic_energy = exodyn::kineticEnergy(model, data, config.q, config.qd);
  r.potential_energy = exodyn::potentialEnergy(model, data, config.q);

  const std::pair<const char*, Eigen::MatrixXd> all[] = {
      {"M", r.M},
      {"coriolis", r.coriolis},
      {"gravity", r.gravity},
      {"elastic", r.elastic},
      {"damping", r.damping},
      {"qdd", r.qdd},
      {"kinetic_energy", Eigen::MatrixXd::Constant(1, 1, r.kinetic_energy)},
      {"potential_energy", Eigen::MatrixXd::Constant(1, 1, r.potential_energy)},
  };
  for (const auto& [name, value] : all) {
    std::string bad = firstNonFinite(name, value);
    if (bad.empty()) continue;
    if (value.size() == 1) bad = std::string(name) + " = " + shortestDecimal(value(0, 0));
    diag.error(config.marks.find(links), links,
               "the initial state gives a non-finite result (" + bad +
                   "): check the magnitudes of the parameters and of the state");
    return std::nullopt;
  }
  return r;
}

std::string evalJson(const EvalResult& r) {
  JsonObject o;
  o.add("n", std::to_string(r.n))
      .add("coordinates", JsonWriter::array(r.coordinates))
      .add("q", JsonWriter::array(r.q))
      .add("qd", JsonWriter::array(r.qd))
      .add("M", JsonWriter::matrix(r.M, 2))
      .add("coriolis", JsonWriter::array(r.coriolis))
      .add("gravity", JsonWriter::array(r.gravity))
      .add("elastic", JsonWriter::array(r.elastic))
      .add("damping", JsonWriter::array(r.damping))
      .add("Q", JsonWriter::array(r.Q))
      .add("qdd", JsonWriter::array(r.qdd))
      .add("kinetic_energy", JsonWriter::number(r.kinetic_energy))
      .add("potential_energy", JsonWriter::number(r.potential_energy));
  return o.str();
}

}  // namespace exosim
