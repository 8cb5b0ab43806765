#include "eval.hpp"

#include <cmath>
#include <cstdio>

#include <exodyn/dynamics.hpp>
#include <exodyn/energy.hpp>
#include <exodyn/rules/mass.hpp>

#include "json.hpp"
#include "loader.hpp"
#include "output_formats.hpp"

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

std::size_t estimatedColumns(const Config& config) {
  const std::size_t n = static_cast<std::size_t>(config.nlinks());
  const bool joint_angles = config.joints_given || config.chart_given;
  return 1 + 9 * n + (joint_angles ? 4 * n : 0) + 5 + config.actuators.size();
}

std::vector<std::string> runWarnings(const Config& cfg, const EvalResult& ev, double output_bytes,
                                     double output_rows, double max_output) {
  std::vector<std::string> out;
  const exodyn::Model& m = cfg.model;
  constexpr double kTwoPi = 2 * 3.14159265358979323846;
  int fastest = -1;
  double omega = 0;
  for (int i = 0; i < cfg.nlinks(); ++i) {
    // Only elastic links have a length of their own (prescribed and rigid ones impose it).
    if (cfg.inputs[static_cast<std::size_t>(i)].length_mode != exodyn::LengthMode::Elastic) continue;
    const exodyn::Link& l = m.link(i);
    if (!(l.stiffness > 0)) {
      out.push_back(Config::linkPath(i).str() + ": " + cfg.linkLabel(i) +
                    " is elastic with stiffness 0: a free slider, nothing holds its length (gravity "
                    "and the swing stretch it without bound); give it a stiffness, or length: {mode: "
                    "prescribed}");
      continue;
    }
    const double w = std::sqrt(l.stiffness / ev.M_diagonal[m.idxLength(i)]);
    if (std::isfinite(w) && w > omega) {
      omega = w;
      fastest = i;
    }
  }
  if (fastest >= 0 && cfg.has_t_end) {
    const double steps = kStepsPerPeriod * omega / kTwoPi * cfg.simulation.t_end;
    if (steps > kManySteps) {
      char buf[64];
      std::snprintf(buf, sizeof buf, "%.3g", steps);
      std::string w = Config::linkPath(fastest).str() + ": the axial oscillation of " + cfg.linkLabel(fastest) +
                      " at " + rounded(omega) + " rad/s (period " + rounded(kTwoPi / omega) +
                      " s) makes the run take about " + buf + " solver steps to t_end = " +
                      shortestDecimal(cfg.simulation.t_end) + " s (" + rounded(kStepsPerPeriod) +
                      " a period)";
      if (steps > static_cast<double>(cfg.simulation.max_steps))
        w += ", more than simulation.max_steps = " + std::to_string(cfg.simulation.max_steps) +
             " (the run will stop there, exit 3)";
      out.push_back(w + "; a lower stiffness, a prescribed length or a shorter t_end runs faster");
    }
  }
  if (output_bytes > kLargeOutput || output_bytes > max_output) {
    char rows[64];
    std::snprintf(rows, sizeof rows, "%.4g", output_rows);
    std::string w = "simulation: the trajectory will be about " + formatSize(output_bytes) + " (" + rows +
                    " rows of t_end / dt_out)";
    if (output_bytes > max_output)
      w += ", more than --max-output " + formatSize(max_output) +
           ": exosim run refuses it (exit 5) unless --max-output raises the limit";
    out.push_back(w);
  }
  return out;
}

std::optional<EvalResult> evaluate(const Config& config, Diagnostics& diag,
                                   const EvalOptions& options) {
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
  // The dense workspace only when M is wanted: at 10,000 links it would take 15 GB.
  exodyn::Data data(model, options.mass_matrix ? exodyn::DenseWorkspace::Eager
                                               : exodyn::DenseWorkspace::OnDemand);
  r.has_M = options.mass_matrix;
  if (options.mass_matrix) {
    exodyn::computeAllTerms(model, data, config.q, config.qd);  // the frames once, every term
    r.M = data.M;
    r.M_diagonal = r.M.diagonal();
  } else {
    exodyn::computeFrames(model, data, config.q);
    exodyn::biasFromFrames(model, data, config.qd);
    r.M_diagonal.resize(3 * n);
    for (int i = 0; i < n; ++i) {
      const exodyn::rules::MassDiagonal<double> d = exodyn::rules::massDiagonal(
          model.muDiag(i), model.link(i).inertia, data.length[i], data.cos_psi[i]);  // M3
      r.M_diagonal[model.idxPhi(i)] = d.phi;
      r.M_diagonal[model.idxPsi(i)] = d.psi;
      r.M_diagonal[model.idxLength(i)] = d.length;
    }
  }
  r.coriolis = data.coriolis;
  r.gravity = data.gravity;
  r.elastic = data.elastic;
  r.damping = data.damping;
  r.qdd = options.mass_matrix
              ? exodyn::forwardDynamics(model, data, config.q, config.qd, config.Q)
              : exodyn::forwardDynamicsRecursive(model, data, config.q, config.qd, config.Q);
  if (data.mass_factor_info != Eigen::Success) {
    diag.error(config.marks.find(links), links,
               "the mass matrix is not positive definite at the initial state, so the "
               "accelerations are undefined");
    return std::nullopt;
  }
  r.kinetic_energy = exodyn::kineticEnergy(model, data, config.q, config.qd);
  r.potential_energy = exodyn::potentialEnergy(model, data, config.q);

  const std::pair<const char*, Eigen::MatrixXd> all[] = {
      {"M", r.has_M ? r.M : Eigen::MatrixXd(r.M_diagonal)},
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
      .add("M", r.has_M ? JsonWriter::matrix(r.M, 2) : std::string("null"))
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
