// exosim — `exosim inverse` without files or terminal (docs/config.md, "exosim inverse"): a
// motion table resolved against a config into (t, q, q̇, q̈) samples, the inverse dynamics of
// each with exodyn::MotionInverse, its rows, and the actuator-sizing summary.
#pragma once

#include <Eigen/Core>

#include <string>
#include <vector>

#include "config.hpp"
#include "diagnostics.hpp"
#include "motion_file.hpp"
#include "output_formats.hpp"

namespace exosim {

/// How the motion is read and prepared.
struct InverseSettings {
  /// "target=source" or "target=-source": the motion column `source` (negated) is exosim's
  /// coordinate `target` (phi_1, theta1_2, l_1, dtheta1_2, ...).
  std::vector<std::string> maps;
  std::string angles;       ///< "rad", "deg", or "" (a Storage file's inDegrees, else rad)
  /// "absolute", "joint", or "" (absolute angles when the motion has them, else joint angles).
  std::string coordinates;
  double filter_hz = 0.0;   ///< > 0: zero-lag Butterworth low-pass of the coordinates
  int filter_order = 4;     ///< even, 2..8
  int stencil = 7;          ///< samples of the differentiation stencil (odd, 3..15)
  double period = 0.0;      ///< > 0: the motion's period, for per-cycle figures
};

/// The motion as exodyn's coordinates, one row a sample.
struct PreparedMotion {
  Eigen::VectorXd t;
  Eigen::MatrixXd q, qd, qdd;  ///< samples × 3n
  std::vector<int> line;       ///< each sample's line in the motion file
  std::string coordinates;     ///< "absolute" or "joint angles"
  std::string rates;           ///< "from the file" or "differentiated"
  std::string lengths;         ///< how l was obtained, for the summary
};

/// Resolves `table` against `cfg` (columns, angle unit, lengths) and prepares q, q̇, q̈:
/// filtered if settings.filter_hz > 0, differentiated by exodyn::differentiate. Reports into
/// `diag` (the motion file's diagnostics) and returns false on any error, including a sample
/// at the angle chart's pole (|cos ψ| ≤ cfg.simulation.cos_psi_margin).
bool prepareMotion(const Config& cfg, const MotionTable& table, const InverseSettings& settings,
                   PreparedMotion* out, Diagnostics* diag);

/// The inverse dynamics of every sample.
struct InverseResult {
  std::vector<std::string> columns;  ///< "t", ... (docs/config.md, "exosim inverse")
  Eigen::MatrixXd rows;              ///< samples × columns
  std::vector<std::string> actuators;
  Eigen::MatrixXd effort, speed, power;  ///< samples × actuators
  Eigen::MatrixXd residual, Q;           ///< samples × 3n
};
InverseResult inverseDynamicsOf(const Config& cfg, const PreparedMotion& motion);

/// The per-sample results as the text of a trajectory file in `format` (exosim inverse -o).
std::string inverseRowsText(const InverseResult& r, OutputFormat format);

/// What is wrong with `settings` beyond their types ("" if nothing): a map that is not
/// TARGET=COLUMN or TARGET=-COLUMN, an odd filter order or one outside 2..8 (with a filter),
/// a stencil that is even or outside 3..15; `*option` is then the option's name ("map",
/// "filter-order", "stencil"). exosim inverse and exosim sweep's `inverse` both check so.
std::string inverseSettingsError(const InverseSettings& settings, std::string* option);

/// The sizing figures of one actuator over the samples [a, b] of the motion: the summary's
/// per-actuator figures (docs/config.md, "exosim inverse"), also exosim sweep's inverse
/// metrics (docs/sweep.md).
struct ActuatorSizing {
  double peak = 0, peak_speed = 0, peak_power = 0, rms = 0, positive_work = 0, negative_work = 0;
};
ActuatorSizing actuatorSizing(const Eigen::VectorXd& t, const InverseResult& r, int actuator, Eigen::Index a,
                              Eigen::Index b);
/// The largest |entry| (0 for an empty matrix): the summary's max_abs_generalized_force (of
/// r.Q) and max_abs_residual (of r.residual).
double maxAbs(const Eigen::MatrixXd& x);

/// The actuator-sizing summary as JSON (docs/config.md), and as Markdown (--report).
std::string sizingJson(const Config& cfg, const PreparedMotion& motion, const InverseResult& r,
                       const InverseSettings& settings, const std::string& motion_file);
std::string sizingMarkdown(const Config& cfg, const PreparedMotion& motion, const InverseResult& r,
                           const InverseSettings& settings, const std::string& motion_file);

}  // namespace exosim
