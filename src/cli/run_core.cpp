// exosim — the simulation of a config, its columns, rows and summary (run_core.hpp).
#include "run_core.hpp"

#include <cmath>
#include <iterator>
#include <utility>

#include <exodyn/names.hpp>

#include "json.hpp"

namespace exosim {

std::vector<std::string> trajectoryColumns(const exodyn::sim::SimulationSystem& sys) {
  const int n = sys.model().nlinks();
  std::vector<std::string> cols{"t"};
  const std::vector<std::string> coords = exodyn::coordinateNames(n);
  for (const std::string& c : coords) cols.push_back(c);
  for (const std::string& c : coords) cols.push_back(exodyn::rateName(c));
  for (int i = 0; i < n; ++i)
    for (const char* axis : {"x_", "y_", "z_"}) cols.push_back(axis + std::to_string(i + 1));
  if (sys.hasJointOtherThanChart()) {  // the joint angles and rates (docs/model.md §12, A1, A2)
    for (int i = 0; i < n; ++i)
      for (int k = 0; k < 2; ++k) cols.push_back(exodyn::jointAngleName(k, i));
    for (int i = 0; i < n; ++i)
      for (int k = 0; k < 2; ++k) cols.push_back(exodyn::rateName(exodyn::jointAngleName(k, i)));
  }
  for (const char* e : {"T", "V", "E", "W_in", "D"}) cols.push_back(e);
  for (const exodyn::sim::Actuator& a : sys.actuators()) cols.push_back(a.name);
  return cols;
}

void sampleValues(const exodyn::sim::SimulationSample& s, std::vector<double>& v) {
  v.clear();
  v.push_back(s.t);
  const exodyn::sim::SimulationSystem& sys = s.system;
  for (Eigen::Index k = 0; k < sys.q().size(); ++k) v.push_back(sys.q()[k]);
  for (Eigen::Index k = 0; k < sys.qd().size(); ++k) v.push_back(sys.qd()[k]);
  const auto& distal = s.system.data().distal;
  // In the user's world: x_world = Cᵀ x_chart, C the base frame (docs/config.md, `chart`).
  const Eigen::Matrix3d& C = sys.joints().baseFrame();
  for (Eigen::Index i = 0; i < distal.cols(); ++i) {
    const Eigen::Vector3d x = C.transpose() * distal.col(i);
    for (Eigen::Index a = 0; a < 3; ++a) v.push_back(x[a]);
  }
  if (sys.hasJointOtherThanChart()) {
    const exodyn::JointData& jd = s.system.jointOutputs();  // A1, A2 at the sample's (q, q̇)
    for (Eigen::Index i = 0; i < jd.theta.cols(); ++i)
      for (Eigen::Index k = 0; k < 2; ++k) v.push_back(jd.theta(k, i));
    for (Eigen::Index i = 0; i < jd.theta.cols(); ++i)
      for (Eigen::Index k = 0; k < 2; ++k) v.push_back(jd.theta_dot(k, i));
  }
  for (double e : {s.T, s.V, s.E, s.work_in, s.dissipated}) v.push_back(e);
  for (Eigen::Index k = 0; k < sys.actuatorForces().size(); ++k) v.push_back(sys.actuatorForces()[k]);
}

const char* statusName(exodyn::sim::SimulationStatus s) {
  switch (s) {
    case exodyn::sim::SimulationStatus::Completed: return "completed";
    case exodyn::sim::SimulationStatus::Singular: return "singular";
    case exodyn::sim::SimulationStatus::Failed: return "failed";
    case exodyn::sim::SimulationStatus::Stopped: return "stopped";
  }
  return "unknown";
}

namespace {
std::string jsonNumberOrNull(double v) { return std::isfinite(v) ? JsonWriter::number(v) : "null"; }
}  // namespace

std::string summaryJson(const exodyn::sim::SimulationResult& r, long rows) {
  const exodyn::sim::SimulationStats& st = r.stats;
  const std::pair<const char*, long> counters[] = {
      {"steps", st.steps},
      {"rhs_evals", st.rhs_evals},
      {"jac_evals", st.jac_evals},
      {"lin_rhs_evals", st.lin_rhs_evals},
      {"err_test_fails", st.err_test_fails},
      {"nonlin_iters", st.nonlin_iters},
      {"nonlin_conv_fails", st.nonlin_conv_fails},
      {"root_evals", st.root_evals},
      {"output_evals", st.output_evals},
      {"lin_iters", st.lin_iters},
      {"prec_evals", st.prec_evals},
  };
  std::string stats_json = "{";
  for (std::size_t k = 0; k < std::size(counters); ++k)
    stats_json += std::string(k ? ", " : "") + JsonWriter::string(counters[k].first) + ": " +
                  std::to_string(counters[k].second);
  stats_json += "}";
  std::string actuators = "[";
  for (std::size_t k = 0; k < r.work.size(); ++k) {
    actuators += std::string(k ? "," : "") + "\n    {\"name\": " + JsonWriter::string(r.work[k].name) +
                 ", \"positive_work\": " + jsonNumberOrNull(r.work[k].positive) +
                 ", \"negative_work\": " + jsonNumberOrNull(r.work[k].negative) + "}";
  }
  actuators += r.work.empty() ? "]" : "\n  ]";
  JsonObject o;
  o.add("status", JsonWriter::string(statusName(r.status)))
      .add("flag_name", JsonWriter::string(r.flag_name))
      .add("message", JsonWriter::string(r.message))
      .add("t_final", jsonNumberOrNull(r.t_final))
      .add("rows", std::to_string(rows))
      .add("stats", stats_json)
      .add("wall_time", jsonNumberOrNull(r.wall_time))
      .add("cpu_time", jsonNumberOrNull(r.cpu_time))
      .add("method", JsonWriter::string(exodyn::sim::integrationMethodName(st.method)))
      .add("linear_solver", JsonWriter::string(exodyn::sim::linearSolverName(st.linear_solver)))
      .add("work_in", jsonNumberOrNull(r.work_in))
      .add("dissipated", jsonNumberOrNull(r.dissipated))
      .add("max_energy_residual", jsonNumberOrNull(r.max_energy_residual))
      .add("actuators", actuators);
  return o.str();
}

exodyn::sim::SimulationResult simulateRows(exodyn::sim::Simulator& sim, const Eigen::VectorXd& q0,
                                           const Eigen::VectorXd& qd0, const RowSink& row) {
  std::vector<double> values;
  bool have_last = false;
  double last_t = 0.0;
  return sim.run(q0, qd0, [&](const exodyn::sim::SimulationSample& s) {
    if (have_last && !(s.t > last_t)) return true;  // a failure at an output time: no repeat
    sampleValues(s, values);
    have_last = true;
    last_t = s.t;
    return row(values, s.t);
  });
}

exodyn::sim::Simulator makeSimulator(const Config& cfg, const volatile std::sig_atomic_t* stop_flag) {
  exodyn::sim::SimulationOptions options = cfg.simulation;
  options.stop_flag = stop_flag;
  // Joints when the config names some or a chart (the base frame); the rows carry the joint
  // angles when some joint is not the chart's (trajectoryColumns).
  const bool joints = cfg.joints_given || cfg.chart_given;
  return exodyn::sim::Simulator(cfg.model, cfg.inputs, joints ? cfg.joints : exodyn::Joints(), cfg.external_forces,
                                std::move(options));
}

}  // namespace exosim
