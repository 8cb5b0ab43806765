// exosim — JSON output: numbers that round-trip, escaped strings (docs/config.md, "eval").
#pragma once

#include <Eigen/Core>

#include <string>
#include <vector>

namespace exosim {

/// The shortest decimal text that reads back as exactly `v` (at most 17 significant
/// digits; std::to_chars, so independent of the locale): "0.1", "-1", "3", "1e+05",
/// "6.123233995736766e-17". Non-finite values give "nan", "inf", "-inf" — for messages
/// only; JSON writers must not pass them (JSON has no such numbers).
std::string shortestDecimal(double v);
/// shortestDecimal(v) appended to `out`, without a temporary string (CSV rows).
void appendShortestDecimal(std::string& out, double v);
/// "[x, y, z]" of shortestDecimal components, each + 0.0 so that a negated axis or a
/// rotated zero prints 0, never -0 (exosim validate's gravity and chart, --print-config).
std::string vectorText(const Eigen::Vector3d& v);

/// Builds JSON text. Only finite numbers may be written: the caller checks first
/// (a non-finite number throws std::domain_error — a bug, not an input error).
class JsonWriter {
 public:
  static std::string number(double v);
  static std::string string(const std::string& s);
  static std::string array(const Eigen::VectorXd& v);
  static std::string array(const std::vector<std::string>& v);
  /// Rows on their own lines, indented by `indent` spaces.
  static std::string matrix(const Eigen::MatrixXd& m, int indent);
};

/// One JSON object with its members in insertion order, one member a line.
class JsonObject {
 public:
  JsonObject& add(const std::string& key, const std::string& json_value);
  std::string str() const;  ///< ends with a newline
  std::string inlineStr() const;  ///< on one line, {"a": 1, "b": 2}: a member of another object

 private:
  std::vector<std::pair<std::string, std::string>> members_;
};

}  // namespace exosim
