// exosim animate — the viewer's data from a run and its config, and the HTML page
// (docs/viewer.md).
#include <algorithm>
#include <cctype>
#include <iostream>
#include <stdexcept>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <exodyn/data.hpp>
#include <exodyn/kinematics.hpp>

#include "animate.hpp"
#include "exit_codes.hpp"
#include "json.hpp"
#include "output_file.hpp"

namespace exosim {

namespace {

/// Columns that belong to a link, by their prefix (docs/config.md, "exosim run" columns).
const char* const kLinkPrefixes[] = {"phi",   "psi", "l",  "dphi", "dpsi",   "dl",     "x",       "y",      "z",
                                     "M_phi", "M_psi", "Fa", "F",   "theta1", "theta2", "dtheta1", "dtheta2", "tau1",
                                     "tau2"};

/// "x_12" -> ("x", 12); anything else -> index 0.
int linkIndexOf(const std::string& name, std::string* prefix) {
  const std::size_t u = name.rfind('_');
  if (u == std::string::npos || u + 1 >= name.size() || name.size() - u > 7) return 0;
  for (std::size_t i = u + 1; i < name.size(); ++i)
    if (name[i] < '0' || name[i] > '9') return 0;
  *prefix = name.substr(0, u);
  return std::stoi(name.substr(u + 1));
}

void appendNumber(std::string& out, double v, int digits) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.*g", digits, v);
  out += buf;
}

std::string headerAt(const RunTable& t, int col) {
  return t.source + ":" + std::to_string(t.header_line) + ":" + std::to_string(t.column_pos[col]) + ": ";
}

}  // namespace

bool buildViewerData(const Config& config, const RunTable& table, const ViewerOptions& options, ViewerData* data,
                     std::vector<std::string>* errors) {
  const std::size_t before = errors->size();
  const int n = config.nlinks();
  const std::string cfg_name = "'" + config.source + "' (" + std::to_string(n) + (n == 1 ? " link)" : " links)");
  // Columns of links the config does not have: the wrong config for this run.
  for (std::size_t c = 0; c < table.columns.size(); ++c) {
    std::string prefix;
    const int k = linkIndexOf(table.columns[c], &prefix);
    if (k == 0) continue;
    if (std::find(std::begin(kLinkPrefixes), std::end(kLinkPrefixes), prefix) == std::end(kLinkPrefixes)) continue;
    if (k > n)
      errors->push_back(headerAt(table, static_cast<int>(c)) + "column '" + table.columns[c] + "' is of link " +
                        std::to_string(k) + ", but the config " + cfg_name +
                        " has no such link: is it the config of this run?");
  }
  // The coordinates every link needs.
  std::vector<int> col_phi(n), col_psi(n), col_l(n), col_xyz(3 * n, -1);
  for (int i = 0; i < n; ++i) {
    const std::string k = std::to_string(i + 1);
    col_phi[i] = table.find("phi_" + k);
    col_psi[i] = table.find("psi_" + k);
    col_l[i] = table.find("l_" + k);
    for (const auto& [col, name] : {std::pair{col_phi[i], "phi_"}, {col_psi[i], "psi_"}, {col_l[i], "l_"}})
      if (col < 0)
        errors->push_back(table.source + ":" + std::to_string(table.header_line) + ": no column '" + name + k +
                          "', which the config " + cfg_name + " needs (" + config.linkLabel(i) +
                          "): is it the config of this run?");
    for (int a = 0; a < 3; ++a) col_xyz[3 * i + a] = table.find(std::string(1, "xyz"[a]) + "_" + k);
  }
  for (const std::string& c : options.columns)
    if (table.find(c) < 0) errors->push_back("exosim animate: --column '" + c + "': " + table.source + " has no such column");
  if (!options.plot.empty() && table.find(options.plot) < 0)
    errors->push_back("exosim animate: --plot '" + options.plot + "': " + table.source + " has no such column");
  if (options.trace >= n)
    errors->push_back("exosim animate: --trace " + std::to_string(options.trace + 1) + ": the config " + cfg_name +
                      " has no such link");
  if (errors->size() != before) return false;

  // Positions by the library's kinematics (rule K2), checked against x_i, y_i, z_i.
  const std::size_t N = table.rows();
  exodyn::Data kin(config.model);
  Eigen::VectorXd q(3 * n);
  std::vector<double> pos(N * 3 * static_cast<std::size_t>(n));
  std::size_t mismatches = 0;
  for (std::size_t r = 0; r < N; ++r) {
    for (int i = 0; i < n; ++i) {
      q[config.model.idxPhi(i)] = table.at(r, col_phi[i]);
      q[config.model.idxPsi(i)] = table.at(r, col_psi[i]);
      q[config.model.idxLength(i)] = table.at(r, col_l[i]);
    }
    exodyn::forwardKinematics(config.model, kin, q);
    for (int i = 0; i < n; ++i)
      for (int a = 0; a < 3; ++a) {
        // in the user's world, as run writes x_i: x_world = C^T x_chart (Config::chart)
        const double v = config.chart.col(a).dot(kin.distal.col(i));
        pos[(r * n + i) * 3 + a] = v;
        const int c = col_xyz[3 * i + a];
        if (c >= 0 && !(std::abs(table.at(r, c) - v) <= 1e-7 * (1.0 + std::abs(v)))) {
          if (++mismatches <= 3)
            errors->push_back(table.source + ":" + std::to_string(table.line[r]) + ": column '" + table.columns[c] +
                              "' = " + shortestDecimal(table.at(r, c)) + ", but the config " + cfg_name +
                              " puts the distal end of " + config.linkLabel(i) + " at " + shortestDecimal(v) +
                              " from this row's coordinates: is it the config of this run (the same parents, the "
                              "same --set)?");
        }
      }
  }
  if (mismatches > 3)
    errors->push_back(table.source + ": " + std::to_string(mismatches - 3) + " more positions differ from the config's");
  if (errors->size() != before) return false;

  // The series embedded for the plots and the force arrows.
  std::vector<std::string> series;
  auto addSeries = [&](const std::string& c) {
    if (table.find(c) >= 0 && std::find(series.begin(), series.end(), c) == series.end()) series.push_back(c);
  };
  for (const char* e : {"T", "V", "E", "W_in", "D"}) addSeries(e);
  std::string axial = "[", torques = "[";
  for (std::size_t c = 0; c < table.columns.size(); ++c) {
    std::string prefix;
    const int k = linkIndexOf(table.columns[c], &prefix);
    if (k < 1 || k > n) continue;
    const std::string entry = "{\"link\":" + std::to_string(k - 1) + ",\"column\":" + JsonWriter::string(table.columns[c]);
    if (prefix == "Fa" || prefix == "F") {
      axial += (axial.size() > 1 ? "," : "") + entry + "}";
    } else if (prefix == "M_phi" || prefix == "M_psi" || prefix == "tau1" || prefix == "tau2") {
      // a ring at the joint: dashed for the phi torque and a joint motor's first axis
      const bool first = prefix == "M_phi" || prefix == "tau1";
      torques += (torques.size() > 1 ? "," : "") + entry + ",\"kind\":\"" + (first ? "phi" : "psi") + "\"}";
    } else {
      continue;
    }
    addSeries(table.columns[c]);
  }
  for (const std::string& c : table.columns)  // external forces' components (Fx_ext_1, ...)
    if (c.size() > 7 && c[0] == 'F' && c.compare(2, 5, "_ext_") == 0) addSeries(c);
  axial += "]";
  torques += "]";
  for (const std::string& c : options.columns) addSeries(c);
  if (!options.plot.empty()) addSeries(options.plot);

  // Decimation (docs/viewer.md, "Large runs"): every stride-th row from the first, and the last.
  const std::size_t per_sample = 18 * 3 * static_cast<std::size_t>(n) + 10 * series.size() + 12;
  std::size_t limit = options.max_samples > 0 ? options.max_samples : kViewerDataBudget / per_sample;
  limit = std::max<std::size_t>(limit, 2);
  std::size_t stride = 1;
  if (N > limit) stride = (N - 1 + (limit - 2)) / (limit - 1);
  std::vector<std::size_t> keep;
  for (std::size_t r = 0; r < N; r += stride) keep.push_back(r);
  if (keep.back() != N - 1) keep.push_back(N - 1);

  const double t_first = table.at(0, 0), t_last = table.at(N - 1, 0);
  const double t_end = config.simulation.t_end;
  const bool failed = config.has_t_end && t_last < t_end - 1e-9 * std::max(1.0, std::abs(t_end));

  std::string j;
  j.reserve(keep.size() * per_sample + 4096);
  j += "{\"format\":1,\"title\":" + JsonWriter::string(options.title.empty() ? config.source + " \u00b7 " + table.source
                                                                              : options.title);
  j += ",\"links\":[";
  for (int i = 0; i < n; ++i) {
    const exodyn::Link& L = config.model.link(i);
    const bool prescribed = i < static_cast<int>(config.inputs.size()) &&
                            exodyn::lengthImposed(config.inputs[i].length_mode);  // or rigid
    j += std::string(i ? "," : "") + "{\"name\":" + JsonWriter::string(config.names[i]) +
         ",\"parent\":" + std::to_string(L.parent == exodyn::kBase ? -1 : L.parent) +
         ",\"com_ratio\":" + shortestDecimal(L.com_ratio) + ",\"rest_length\":" + shortestDecimal(L.rest_length) +
         ",\"prescribed\":" + (prescribed ? "true" : "false") + "}";
  }
  const Eigen::Vector3d g = config.chart.transpose() * config.model.gravity();  // the config's, in the world
  j += "],\"gravity\":[" + shortestDecimal(g[0]) + "," + shortestDecimal(g[1]) + "," + shortestDecimal(g[2]) + "]";
  j += ",\"chart\":[";  // C, row-major: the angle chart's frame from the world's (cos psi is measured there)
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) j += (r || c ? "," : "") + shortestDecimal(config.chart(r, c));
  j += "]";
  j += ",\"samples\":" + std::to_string(N) + ",\"stride\":" + std::to_string(stride);
  j += ",\"failed\":" + std::string(failed ? "true" : "false");
  j += ",\"message\":" +
       JsonWriter::string(failed ? "the run stopped at t = " + shortestDecimal(t_last) + " s, before simulation.t_end = " +
                                       shortestDecimal(t_end) + " s (a failed or interrupted run)"
                                 : "");
  j += ",\"singular_threshold\":" + shortestDecimal(options.singular_threshold);
  j += ",\"trace\":" + std::to_string(options.trace == -2 ? n - 1 : options.trace);
  std::string plot = options.plot;
  if (plot.empty()) {
    for (const std::string& s : series)
      if (s != "T" && s != "V" && s != "E" && s != "W_in" && s != "D") { plot = s; break; }
    if (plot.empty() && !series.empty()) plot = series.back();
  }
  j += ",\"plot\":" + JsonWriter::string(plot);
  j += ",\"axial\":" + axial + ",\"torques\":" + torques;
  j += ",\"t\":[";
  for (std::size_t k = 0; k < keep.size(); ++k) {
    if (k) j += ',';
    appendShortestDecimal(j, table.at(keep[k], 0));
  }
  j += "],\"pos\":[";
  for (std::size_t k = 0; k < keep.size(); ++k)
    for (std::size_t a = 0; a < 3 * static_cast<std::size_t>(n); ++a) {
      if (k || a) j += ',';
      appendNumber(j, pos[keep[k] * 3 * n + a], 12);
    }
  j += "],\"series_order\":" + JsonWriter::array(series) + ",\"series\":{";
  for (std::size_t s = 0; s < series.size(); ++s) {
    const int c = table.find(series[s]);
    j += (s ? ",\"" : "\"") + series[s] + "\":[";
    for (std::size_t k = 0; k < keep.size(); ++k) {
      if (k) j += ',';
      appendNumber(j, table.at(keep[k], c), 7);
    }
    j += "]";
  }
  j += "}}";
  // Safe inside <script>: no '<' at all ("</script>" in a link's name), as JSON's \u003c.
  std::string safe;
  safe.reserve(j.size());
  for (char ch : j) {
    if (ch == '<') safe += "\\u003c";
    else safe += ch;
  }
  data->json = std::move(safe);
  data->samples = N;
  data->kept = keep.size();
  data->stride = stride;
  data->failed = failed;
  data->t_first = t_first;
  data->t_last = t_last;
  return true;
}

std::string viewerHtml(const ViewerData& data) {
  std::string page = viewerTemplate();
  const std::string marker = "@EXODYN_DATA@";
  const std::size_t at = page.find(marker);
  if (at == std::string::npos) throw std::logic_error("viewerTemplate() lacks @EXODYN_DATA@");
  page.replace(at, marker.size(), data.json);
  return page;
}

}  // namespace exosim

// ---- exosim run --html -------------------------------------------------------------------

namespace exosim {

int RunViewer::check(const std::string& trajectory_path) const {
  if (!enabled()) return kExitOk;
  const std::size_t dot = path_.rfind('.');
  std::string ext = dot == std::string::npos ? "" : path_.substr(dot + 1);
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (ext != "html" && ext != "htm") {
    std::cerr << "exosim: --html '" << path_ << "': the viewer is an .html file (a GIF or PNG: exosim animate)\n";
    return kExitUsage;
  }
  if (path_ == trajectory_path) {
    std::cerr << "exosim: --output and --html name the same file '" << path_ << "'\n";
    return kExitUsage;
  }
  return kExitOk;
}

void RunViewer::row(const std::vector<std::string>& columns, const std::vector<double>& values) {
  if (!enabled()) return;
  if (table_.columns.empty()) {
    table_.columns = columns;
    table_.column_pos.assign(columns.size(), 0);
    for (std::size_t i = 0; i < columns.size(); ++i) table_.column_pos[i] = static_cast<int>(i) + 1;
  }
  table_.values.insert(table_.values.end(), values.begin(), values.end());
  table_.line.push_back(static_cast<int>(table_.line.size()) + 2);
}

int RunViewer::write(bool quiet) {
  if (!enabled()) return kExitOk;
  if (table_.rows() == 0) {
    std::cerr << "exosim: --html '" << path_ << "' not written: the run has no sample\n";
    return kExitOk;  // the run's own failure says the rest
  }
  table_.source = "the run";
  ViewerData data;
  std::vector<std::string> errors;
  ViewerOptions options;
  if (!buildViewerData(config_, table_, options, &data, &errors)) {  // a bug: the run's own rows
    for (const std::string& e : errors) std::cerr << "exosim: internal error: --html: " << e << '\n';
    return kExitInternal;
  }
  if (data.stride > 1 && !quiet)
    std::cerr << "exosim: --html: 1 in every " << data.stride << " of the " << data.samples
              << " samples is shown (docs/viewer.md, \"Large runs\")\n";
  OutputFile out;
  std::string error;
  if (!out.open(path_, &error) || (out.write(viewerHtml(data)), !out.commit(&error))) {  // commit() names a failed write
    std::cerr << "exosim: " << error << '\n';
    return kExitIo;
  }
  return kExitOk;
}

}  // namespace exosim
