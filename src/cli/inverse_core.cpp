// exosim — `exosim inverse` without files or terminal (inverse_core.hpp).
#include "inverse_core.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <memory>

#include <exodyn/differentiation.hpp>
#include <exodyn/filter.hpp>
#include <exodyn/inverse_motion.hpp>
#include <exodyn/joints.hpp>
#include <exodyn/names.hpp>

#include "json.hpp"
#include "loader.hpp"

namespace exosim {

namespace {

constexpr double kPi = 3.14159265358979323846;

/// A column of the motion as one of exosim's coordinates: its index and sign.
struct Source {
  int column = -1;
  double sign = 1.0;
  bool found() const { return column >= 0; }
};

bool isAngleName(const std::string& name) {
  const std::string base = name[0] == 'd' ? name.substr(1) : name;
  return base.rfind("phi_", 0) == 0 || base.rfind("psi_", 0) == 0 || base.rfind("theta", 0) == 0;
}

}  // namespace

bool prepareMotion(const Config& cfg, const MotionTable& table, const InverseSettings& settings,
                   PreparedMotion* out, Diagnostics* diag) {
  const exodyn::Model& m = cfg.model;
  const int n = m.nlinks(), nq = m.nq();
  const Eigen::Index ns = static_cast<Eigen::Index>(table.t.size());
  const SourceMark header{1, 1};
  // Column mapping: the identity, then --map target=[-]source.
  std::map<std::string, Source> src;
  for (std::size_t k = 0; k < table.columns.size(); ++k) src[table.columns[k]] = {static_cast<int>(k), 1.0};
  for (const std::string& map : settings.maps) {
    const std::size_t eq = map.find('=');
    std::string target = map.substr(0, eq), from = map.substr(eq + 1);
    double sign = 1.0;
    if (!from.empty() && from[0] == '-') {
      sign = -1.0;
      from = from.substr(1);
    }
    const int c = table.columnIndex(from);
    if (c < 0) {
      std::string msg = "--map " + map + ": the motion has no column '" + from + "'";
      const std::string guess = didYouMean(from, table.columns);
      if (!guess.empty()) msg += "; did you mean '" + guess + "'?";
      diag->error(header, std::string(), msg);
      return false;
    }
    src[target] = {c, sign};
  }
  const bool deg = settings.angles == "deg" || (settings.angles.empty() && table.in_degrees);
  auto column = [&](const std::string& name, Eigen::VectorXd* v) {
    auto it = src.find(name);
    if (it == src.end()) return false;
    const double scale = it->second.sign * (deg && isAngleName(name) ? kPi / 180.0 : 1.0);
    *v = scale * table.values.col(it->second.column);
    return true;
  };
  auto has = [&](const std::string& name) { return src.count(name) != 0; };

  bool absolute = false, joint = false;
  for (int i = 0; i < n; ++i) {
    absolute |= has(exodyn::coordinateName(exodyn::Coordinate::Phi, i)) ||
                has(exodyn::coordinateName(exodyn::Coordinate::Psi, i));
    joint |= has(exodyn::jointAngleName(0, i)) || has(exodyn::jointAngleName(1, i));
  }
  if (absolute && joint) {  // exosim's own run output: the integrated state phi, psi is used
    if (settings.coordinates == "joint") absolute = false;
    else joint = false;
  } else if (settings.coordinates == "joint" && !joint) {
    diag->error(header, std::string(), "--coordinates joint: the motion has no joint-angle columns (theta1_i)");
    return false;
  } else if (settings.coordinates == "absolute" && !absolute) {
    diag->error(header, std::string(), "--coordinates absolute: the motion has no absolute angles (phi_i, psi_i)");
    return false;
  }
  if (!absolute && !joint) {
    diag->error(header, std::string(),
                "the motion has no coordinate columns: expected phi_i and psi_i (absolute angles) or theta1_i "
                "(and theta2_i, joint angles) for links 1.." + std::to_string(n) +
                    " (use --map theta1_1=COLUMN for other names)");
    return false;
  }
  // The angle columns (2 per link) of the chosen kind; missing second joint angles are 0.
  Eigen::MatrixXd ang(ns, 2 * n), ang_rate(ns, 2 * n);
  bool rates_given = settings.filter_hz <= 0;
  for (int i = 0; i < n; ++i)
    for (int k = 0; k < 2; ++k) {
      const std::string name = absolute ? exodyn::coordinateName(k == 0 ? exodyn::Coordinate::Phi : exodyn::Coordinate::Psi, i)
                                        : exodyn::jointAngleName(k, i);
      Eigen::VectorXd v;
      if (!column(name, &v)) {
        if (joint && k == 1) {
          ang.col(2 * i + k).setZero();
          ang_rate.col(2 * i + k).setZero();
          continue;
        }
        diag->error(header, std::string(),
                    "the motion has no column '" + name + "' (" + cfg.linkLabel(i) +
                        "); every link needs its angles (use --map " + name + "=COLUMN for another name)");
        return false;
      }
      ang.col(2 * i + k) = v;
      Eigen::VectorXd r;
      if (column(exodyn::rateName(name), &r)) ang_rate.col(2 * i + k) = r;
      else rates_given = false;
    }
  // Lengths: prescribed from the config's delta(t) (exact); elastic from l_i, else rest_length.
  Eigen::MatrixXd len(ns, n), len_rate(ns, n), len_acc(ns, n);
  std::vector<bool> len_from_file(static_cast<std::size_t>(n), false);
  bool any_file_len = false, all_rates = rates_given;
  for (int i = 0; i < n; ++i) {
    const exodyn::LinkInputs& in = cfg.inputs[static_cast<std::size_t>(i)];
    if (exodyn::lengthImposed(in.length_mode)) {  // rigid: delta = 0
      for (Eigen::Index s = 0; s < ns; ++s) {
        double dl = 0, dld = 0, dldd = 0;
        in.delta_length.eval(table.t[static_cast<std::size_t>(s)], dl, dld, dldd);
        len(s, i) = m.link(i).rest_length + dl;
        len_rate(s, i) = dld;
        len_acc(s, i) = dldd;
      }
      continue;
    }
    Eigen::VectorXd v;
    if (column(exodyn::coordinateName(exodyn::Coordinate::Length, i), &v)) {
      len.col(i) = v;
      len_from_file[static_cast<std::size_t>(i)] = any_file_len = true;
      Eigen::VectorXd r;
      if (column(exodyn::rateName(exodyn::coordinateName(exodyn::Coordinate::Length, i)), &r)) len_rate.col(i) = r;
      else all_rates = false;
    } else {
      len.col(i).setConstant(m.link(i).rest_length);
      len_rate.col(i).setZero();
      len_acc.col(i).setZero();
    }
  }
  Eigen::VectorXd t = Eigen::Map<const Eigen::VectorXd>(table.t.data(), ns);
  try {
    if (settings.filter_hz > 0) {
      // Uniform to 1e-3 of the mean step: times written with few decimals (60 Hz to 6 digits:
      // 4e-5) are uniform for the filter's purpose.
      const double h = (t[ns - 1] - t[0]) / static_cast<double>(ns - 1);
      for (Eigen::Index s = 1; s < ns; ++s)
        if (!(std::abs(t[s] - t[s - 1] - h) <= 1e-3 * h)) {
          diag->error(SourceMark{table.line[static_cast<std::size_t>(s)], 1}, std::string(),
                      "--filter-hz needs uniformly sampled times (every step within 1e-3 of the mean step " +
                          shortestDecimal(h) + " s); the step to t = " + shortestDecimal(t[s]) + " s is " +
                          shortestDecimal(t[s] - t[s - 1]) + " s: resample the motion first");
          return false;
        }
      const exodyn::ButterworthLowpass f(settings.filter_order, settings.filter_hz, exodyn::meanSampleRate(t));
      if (ns < f.minSamples()) {
        diag->error(header, std::string(),
                    "--filter-hz: the zero-lag filter of order " + std::to_string(settings.filter_order) + " needs at least " +
                        std::to_string(f.minSamples()) + " samples, found " + std::to_string(ns));
        return false;
      }
      exodyn::filtfilt(f, ang, ang);
      for (int i = 0; i < n; ++i)
        if (len_from_file[static_cast<std::size_t>(i)]) {
          Eigen::VectorXd c = len.col(i);
          exodyn::filtfilt(f, c, c);
          len.col(i) = c;
        }
    }
    if (ns < settings.stencil) {
      diag->error(header, std::string(),
                  "differentiating the motion needs at least " + std::to_string(settings.stencil) +
                      " samples (the stencil), found " + std::to_string(ns));
      return false;
    }
    if (!rates_given) exodyn::differentiate(t, ang, 1, settings.stencil, ang_rate);
    for (int i = 0; i < n; ++i)
      if (len_from_file[static_cast<std::size_t>(i)] && !all_rates) {
        Eigen::VectorXd c = len.col(i), d(ns);
        exodyn::differentiate(t, c, 1, settings.stencil, d);
        len_rate.col(i) = d;
      }
  } catch (const std::invalid_argument& e) {
    diag->error(header, std::string(), e.what());
    return false;
  }
  // q and q̇ per sample.
  out->t = t;
  out->q.setZero(ns, nq);
  out->qd.setZero(ns, nq);
  out->qdd.setZero(ns, nq);
  out->line = table.line;
  exodyn::JointData jd(m);
  Eigen::VectorXd q(nq), qd(nq);
  Eigen::Matrix2Xd th(2, n), thd(2, n);
  for (Eigen::Index s = 0; s < ns; ++s) {
    q.setZero();
    qd.setZero();
    for (int i = 0; i < n; ++i) {
      if (absolute) {
        q[m.idxPhi(i)] = ang(s, 2 * i);
        q[m.idxPsi(i)] = ang(s, 2 * i + 1);
        qd[m.idxPhi(i)] = ang_rate(s, 2 * i);
        qd[m.idxPsi(i)] = ang_rate(s, 2 * i + 1);
      } else {
        for (int k = 0; k < 2; ++k) {
          th(k, i) = ang(s, 2 * i + k);
          thd(k, i) = ang_rate(s, 2 * i + k);
        }
      }
      q[m.idxLength(i)] = len(s, i);
      qd[m.idxLength(i)] = len_rate(s, i);
    }
    if (joint) exodyn::configurationFromJointAngles(m, cfg.joints, jd, th, thd, q, qd);  // B1
    for (int i = 0; i < n; ++i) {
      const double c = std::cos(q[m.idxPsi(i)]);
      if (std::abs(c) <= std::max(cfg.simulation.cos_psi_margin, 1e-9)) {
        diag->error(SourceMark{table.line[static_cast<std::size_t>(s)], 1}, std::string(),
                    "at t = " + shortestDecimal(t[s]) + " s the motion puts " + cfg.linkLabel(i) +
                        " on the angle chart's pole (|cos psi| = " + rounded(std::abs(c)) +
                        " <= simulation.cos_psi_margin): phi, psi are singular there; choose a chart whose pole "
                        "the links do not point along (docs/config.md, \"The angle chart\")");
        return false;
      }
      if (!(q[m.idxLength(i)] > 0)) {
        diag->error(SourceMark{table.line[static_cast<std::size_t>(s)], 1}, std::string(),
                    "at t = " + shortestDecimal(t[s]) + " s the length of " + cfg.linkLabel(i) + " is " +
                        shortestDecimal(q[m.idxLength(i)]) + " m; lengths must be > 0");
        return false;
      }
    }
    out->q.row(s) = q.transpose();
    out->qd.row(s) = qd.transpose();
  }
  // φ continuous (joint angles give φ in (−π, π]).
  for (int i = 0; i < n && joint; ++i)
    for (Eigen::Index s = 1; s < ns; ++s) {
      double& phi = out->q(s, m.idxPhi(i));
      const double prev = out->q(s - 1, m.idxPhi(i));
      phi -= 2 * kPi * std::round((phi - prev) / (2 * kPi));
    }
  // q̈: the angles' and file lengths' rates differentiated; prescribed lengths exact.
  Eigen::MatrixXd acc(ns, nq);
  exodyn::differentiate(t, out->qd, 1, settings.stencil, acc);
  out->qdd = acc;
  for (int i = 0; i < n; ++i)
    if (!len_from_file[static_cast<std::size_t>(i)]) out->qdd.col(m.idxLength(i)) = len_acc.col(i);
  out->coordinates = absolute ? "absolute" : "joint angles";
  out->rates = rates_given && (all_rates || !any_file_len) ? "from the file" : "differentiated";
  out->lengths = any_file_len ? "from the file (elastic links), prescribed ones from the config"
                              : "rest_length (elastic links), prescribed ones from the config";
  return true;
}

InverseResult inverseDynamicsOf(const Config& cfg, const PreparedMotion& motion) {
  const exodyn::Model& m = cfg.model;
  const int n = m.nlinks(), nq = m.nq();
  exodyn::MotionInverse inv(m, cfg.joints, cfg.actuators, cfg.external_forces, exodyn::prescribedFlags(cfg.inputs));
  InverseResult r;
  const int na = static_cast<int>(cfg.actuators.size());
  for (const exodyn::MotionActuator& a : cfg.actuators) r.actuators.push_back(a.name());
  const std::vector<std::string> coords = exodyn::coordinateNames(n);
  r.columns = {"t"};
  const bool angles = exodyn::hasJointOtherThanChart(cfg.joints);  // as exosim run
  for (int i = 0; i < n && angles; ++i)
    for (int k = 0; k < 2; ++k) r.columns.push_back(exodyn::jointAngleName(k, i));
  for (int i = 0; i < n && angles; ++i)
    for (int k = 0; k < 2; ++k) r.columns.push_back(exodyn::rateName(exodyn::jointAngleName(k, i)));
  for (const std::string& c : coords) r.columns.push_back("Q_" + c);
  for (const std::string& a : r.actuators) r.columns.push_back(a);
  for (const std::string& a : r.actuators) r.columns.push_back("speed_" + a);
  for (const std::string& a : r.actuators) r.columns.push_back("P_" + a);
  for (const std::string& c : coords) r.columns.push_back("res_" + c);
  for (int i = 0; i < n; ++i)
    for (const char* a : {"Rx_", "Ry_", "Rz_"}) r.columns.push_back(a + std::to_string(i + 1));
  for (int i = 0; i < n; ++i)
    for (const char* a : {"Rpx_", "Rpy_", "Rpz_"}) r.columns.push_back(a + std::to_string(i + 1));
  const Eigen::Index ns = motion.t.size();
  r.rows.setZero(ns, static_cast<Eigen::Index>(r.columns.size()));
  r.effort.setZero(ns, na);
  r.speed.setZero(ns, na);
  r.power.setZero(ns, na);
  r.residual.setZero(ns, nq);
  r.Q.setZero(ns, nq);
  const Eigen::Matrix3d Ct = cfg.chart.transpose();  // the user's world from the chart's frame
  for (Eigen::Index s = 0; s < ns; ++s) {
    inv.compute(motion.t[s], motion.q.row(s).transpose(), motion.qd.row(s).transpose(), motion.qdd.row(s).transpose());
    Eigen::Index c = 0;
    auto put = [&](double v) { r.rows(s, c++) = v; };
    put(motion.t[s]);
    const exodyn::JointData& jd = inv.jointData();
    for (int i = 0; i < n && angles; ++i)
      for (int k = 0; k < 2; ++k) put(jd.theta(k, i));
    for (int i = 0; i < n && angles; ++i)
      for (int k = 0; k < 2; ++k) put(jd.theta_dot(k, i));
    for (int k = 0; k < nq; ++k) put(inv.generalizedForces()[k]);
    for (int a = 0; a < na; ++a) put(inv.efforts()[a]);
    for (int a = 0; a < na; ++a) put(inv.speeds()[a]);
    for (int a = 0; a < na; ++a) put(inv.powers()[a]);
    for (int k = 0; k < nq; ++k) put(inv.residuals()[k]);
    for (int i = 0; i < n; ++i) {
      const Eigen::Vector3d R = Ct * inv.reactions().col(i);
      for (int a = 0; a < 3; ++a) put(R[a]);
    }
    for (int i = 0; i < n; ++i)
      for (int a = 0; a < 3; ++a) put(inv.reactionsInParentFrame()(a, i));
    if (na > 0) {  // no actuators: the s-by-0 matrices have no data (row(s) would offset null)
      r.effort.row(s) = inv.efforts().transpose();
      r.speed.row(s) = inv.speeds().transpose();
      r.power.row(s) = inv.powers().transpose();
    }
    r.residual.row(s) = inv.residuals().transpose();
    r.Q.row(s) = inv.generalizedForces().transpose();
  }
  return r;
}

std::string inverseRowsText(const InverseResult& r, OutputFormat format) {
  const std::unique_ptr<TrajectoryWriter> writer = makeTrajectoryWriter(format, r.columns);
  std::string rows;
  writer->begin(rows);
  for (Eigen::Index s = 0; s < r.rows.rows(); ++s) {
    const Eigen::VectorXd row = r.rows.row(s).transpose();
    writer->row(row.data(), rows);
  }
  std::string tail;
  writer->end(tail);
  return writer->headerAtEnd() ? tail + rows : rows + tail;
}

std::string inverseSettingsError(const InverseSettings& settings, std::string* option) {
  for (const std::string& map : settings.maps)
    if (map.find('=') == std::string::npos || map.find('=') == 0 || map.back() == '=') {
      *option = "map";
      return "expects TARGET=COLUMN or TARGET=-COLUMN (e.g. theta1_2=-knee_angle_r), found '" + map + "'";
    }
  if (settings.filter_hz > 0 &&
      (settings.filter_order % 2 != 0 || settings.filter_order < 2 || settings.filter_order > 8)) {
    *option = "filter-order";
    return "must be even, 2..8, found " + std::to_string(settings.filter_order);
  }
  if (settings.stencil % 2 == 0 || settings.stencil < 3 || settings.stencil > 15) {
    *option = "stencil";
    return "must be odd, 3..15, found " + std::to_string(settings.stencil);
  }
  return "";
}

ActuatorSizing actuatorSizing(const Eigen::VectorXd& t, const InverseResult& r, int act, Eigen::Index a,
                              Eigen::Index b) {
  ActuatorSizing z;
  double sq = 0;
  for (Eigen::Index s = a; s <= b; ++s) {
    z.peak = std::max(z.peak, std::abs(r.effort(s, act)));
    z.peak_speed = std::max(z.peak_speed, std::abs(r.speed(s, act)));
    z.peak_power = std::max(z.peak_power, std::abs(r.power(s, act)));
    if (s == b) break;
    const double h = t[s + 1] - t[s];
    const double p0 = r.power(s, act), p1 = r.power(s + 1, act);
    // Trapezoid of P⁺ and P⁻, split exactly where P changes sign within the step.
    if ((p0 >= 0) == (p1 >= 0)) {
      (p0 >= 0 ? z.positive_work : z.negative_work) += 0.5 * h * (p0 + p1);
    } else {
      const double f = p0 / (p0 - p1);
      (p0 >= 0 ? z.positive_work : z.negative_work) += 0.5 * f * h * p0;
      (p1 >= 0 ? z.positive_work : z.negative_work) += 0.5 * (1 - f) * h * p1;
    }
    const double e0 = r.effort(s, act), e1 = r.effort(s + 1, act);
    sq += h * (e0 * e0 + e0 * e1 + e1 * e1) / 3.0;  // exact for a piecewise-linear effort
  }
  const double span = t[b] - t[a];
  z.rms = span > 0 ? std::sqrt(sq / span) : std::abs(r.effort(a, act));
  return z;
}

double maxAbs(const Eigen::MatrixXd& x) { return x.size() ? x.cwiseAbs().maxCoeff() : 0.0; }

namespace {

std::string unitOf(const std::string& name) { return name.rfind("F", 0) == 0 ? "N" : "N m"; }
std::string speedUnitOf(const std::string& name) { return name.rfind("F", 0) == 0 ? "m/s" : "rad/s"; }

/// The complete cycles [t0 + kT, t0 + (k+1)T] as sample ranges (nearest samples).
std::vector<std::pair<Eigen::Index, Eigen::Index>> cycles(const Eigen::VectorXd& t, double T) {
  std::vector<std::pair<Eigen::Index, Eigen::Index>> c;
  if (!(T > 0)) return c;
  const Eigen::Index ns = t.size();
  auto nearest = [&](double x) {
    Eigen::Index k = static_cast<Eigen::Index>(std::lower_bound(t.data(), t.data() + ns, x) - t.data());
    if (k >= ns) return ns - 1;
    if (k > 0 && std::abs(t[k - 1] - x) < std::abs(t[k] - x)) --k;
    return k;
  };
  const double tol = 1e-9 * std::max(1.0, std::abs(T));
  for (int k = 0;; ++k) {
    const double a = t[0] + k * T, b = a + T;
    if (b > t[ns - 1] + tol) break;
    c.push_back({nearest(a), nearest(b)});
  }
  return c;
}

}  // namespace

std::string sizingJson(const Config& cfg, const PreparedMotion& motion, const InverseResult& r,
                       const InverseSettings& settings, const std::string& motion_file) {
  const Eigen::Index ns = motion.t.size();
  JsonObject filter;
  if (settings.filter_hz > 0)
    filter.add("type", JsonWriter::string("butterworth zero-lag (forward-backward)"))
        .add("cutoff_hz", JsonWriter::number(settings.filter_hz))
        .add("order", JsonWriter::number(settings.filter_order))
        .add("effective_order", JsonWriter::number(2 * settings.filter_order));
  const auto cyc = cycles(motion.t, settings.period);
  std::string acts = "[";
  for (std::size_t a = 0; a < r.actuators.size(); ++a) {
    const std::string& name = r.actuators[a];
    auto fig = [&](JsonObject o, const ActuatorSizing& z) {
      return o.add("peak", JsonWriter::number(z.peak))
          .add("peak_speed", JsonWriter::number(z.peak_speed))
          .add("peak_power", JsonWriter::number(z.peak_power))
          .add("rms", JsonWriter::number(z.rms))
          .add("positive_work", JsonWriter::number(z.positive_work))
          .add("negative_work", JsonWriter::number(z.negative_work));
    };
    JsonObject head;
    head.add("name", JsonWriter::string(name)).add("unit", JsonWriter::string(unitOf(name)))
        .add("speed_unit", JsonWriter::string(speedUnitOf(name)));
    JsonObject o = fig(head, actuatorSizing(motion.t, r, static_cast<int>(a), 0, ns - 1));
    if (!cyc.empty()) {
      std::string list = "[";
      for (std::size_t k = 0; k < cyc.size(); ++k)
        list += (k ? ", " : "") + fig(JsonObject()
                                          .add("t_start", JsonWriter::number(motion.t[cyc[k].first]))
                                          .add("t_end", JsonWriter::number(motion.t[cyc[k].second])),
                                      actuatorSizing(motion.t, r, static_cast<int>(a), cyc[k].first, cyc[k].second))
                                      .inlineStr();
      o.add("cycles", list + "]");
    }
    acts += std::string(a ? "," : "") + "\n    " + o.inlineStr();
  }
  acts += "\n  ]";
  const double qmax = maxAbs(r.Q);
  return JsonObject()
             .add("motion", JsonWriter::string(motion_file))
             .add("samples", JsonWriter::number(static_cast<double>(ns)))
             .add("t_start", JsonWriter::number(motion.t[0]))
             .add("t_end", JsonWriter::number(motion.t[ns - 1]))
             .add("coordinates", JsonWriter::string(motion.coordinates))
             .add("rates", JsonWriter::string(motion.rates))
             .add("lengths", JsonWriter::string(motion.lengths))
             .add("differentiation", JsonObject()
                                         .add("method", JsonWriter::string("local Lagrange polynomial"))
                                         .add("stencil", JsonWriter::number(settings.stencil))
                                         .inlineStr())
             .add("filter", settings.filter_hz > 0 ? filter.inlineStr() : "null")
             .add("period", settings.period > 0 ? JsonWriter::number(settings.period) : "null")
             .add("actuators", acts)
             .add("max_abs_generalized_force", JsonWriter::number(qmax))
             .add("max_abs_residual", JsonWriter::number(maxAbs(r.residual)))
             .add("links", JsonWriter::number(cfg.nlinks()))
             .str();
}

std::string sizingMarkdown(const Config& cfg, const PreparedMotion& motion, const InverseResult& r,
                           const InverseSettings& settings, const std::string& motion_file) {
  const Eigen::Index ns = motion.t.size();
  auto num = [](double v) { return rounded(v); };
  std::string md = "# Actuator sizing\n\n";
  md += "Motion `" + motion_file + "`: " + std::to_string(ns) + " samples, t = " + num(motion.t[0]) + " to " +
        num(motion.t[ns - 1]) + " s; " + motion.coordinates + ", rates " + motion.rates + "; ";
  md += settings.filter_hz > 0 ? "zero-lag Butterworth low-pass at " + num(settings.filter_hz) + " Hz (order " +
                                     std::to_string(settings.filter_order) + ", applied forward and backward).\n\n"
                               : "no filter.\n\n";
  md += "| actuator | peak | peak speed | peak power [W] | RMS | positive work [J] | negative work [J] |\n";
  md += "|---|---|---|---|---|---|---|\n";
  for (std::size_t a = 0; a < r.actuators.size(); ++a) {
    const std::string& name = r.actuators[a];
    const ActuatorSizing z = actuatorSizing(motion.t, r, static_cast<int>(a), 0, ns - 1);
    md += "| `" + name + "` | " + num(z.peak) + " " + unitOf(name) + " | " + num(z.peak_speed) + " " +
          speedUnitOf(name) + " | " + num(z.peak_power) + " | " + num(z.rms) + " " + unitOf(name) + " | " +
          num(z.positive_work) + " | " + num(z.negative_work) + " |\n";
  }
  const auto cyc = cycles(motion.t, settings.period);
  if (!cyc.empty()) {
    md += "\nPer cycle (period " + num(settings.period) + " s): positive / negative work [J]\n\n| cycle |";
    for (const std::string& name : r.actuators) md += " `" + name + "` |";
    md += "\n|---|";
    for (std::size_t a = 0; a < r.actuators.size(); ++a) md += "---|";
    md += "\n";
    for (std::size_t k = 0; k < cyc.size(); ++k) {
      md += "| " + std::to_string(k + 1) + " |";
      for (std::size_t a = 0; a < r.actuators.size(); ++a) {
        const ActuatorSizing z = actuatorSizing(motion.t, r, static_cast<int>(a), cyc[k].first, cyc[k].second);
        md += " " + num(z.positive_work) + " / " + num(z.negative_work) + " |";
      }
      md += "\n";
    }
  }
  md += "\nNegative work is what the actuator absorbs: the energy a back-drivable motor could recuperate.\n";
  md += "Largest residual generalized force: " + num(maxAbs(r.residual)) + " (of a largest generalized force " +
        num(maxAbs(r.Q)) + ")" + (cfg.actuators.empty() ? "; the config declares no actuators" : "") + ".\n";
  return md;
}

}  // namespace exosim
