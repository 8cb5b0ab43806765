#include "json.hpp"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <system_error>

namespace exosim {

void appendShortestDecimal(std::string& out, double v) {
  if (std::isnan(v)) {
    out += "nan";
    return;
  }
  if (std::isinf(v)) {
    out += v > 0 ? "inf" : "-inf";
    return;
  }
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  if (r.ec != std::errc()) throw std::runtime_error("shortestDecimal: to_chars failed");
  out.append(buf, r.ptr);
}

std::string shortestDecimal(double v) {
  std::string s;
  appendShortestDecimal(s, v);
  return s;
}

std::string vectorText(const Eigen::Vector3d& v) {
  return "[" + shortestDecimal(v[0] + 0.0) + ", " + shortestDecimal(v[1] + 0.0) + ", " + shortestDecimal(v[2] + 0.0) + "]";
}

std::string JsonWriter::number(double v) {
  if (!std::isfinite(v)) throw std::domain_error("JSON has no number " + shortestDecimal(v));
  // to_chars writes "1e+05", "-0", "3": all valid JSON numbers.
  return shortestDecimal(v);
}

std::string JsonWriter::string(const std::string& s) {
  std::string out = "\"";
  for (char ch : s) {
    const auto c = static_cast<unsigned char>(ch);
    switch (c) {
      case '"': out += "\\\""; break;
      case '\\': out += "\\\\"; break;
      case '\n': out += "\\n"; break;
      case '\r': out += "\\r"; break;
      case '\t': out += "\\t"; break;
      case '\b': out += "\\b"; break;
      case '\f': out += "\\f"; break;
      default:
        if (c < 0x20) {
          char buf[8];
          std::snprintf(buf, sizeof buf, "\\u%04x", c);
          out += buf;
        } else {
          out += ch;  // UTF-8 passes through
        }
    }
  }
  return out + "\"";
}

std::string JsonWriter::array(const Eigen::VectorXd& v) {
  std::string out = "[";
  for (Eigen::Index i = 0; i < v.size(); ++i) out += (i ? ", " : "") + number(v[i]);
  return out + "]";
}

std::string JsonWriter::array(const std::vector<std::string>& v) {
  std::string out = "[";
  for (std::size_t i = 0; i < v.size(); ++i) out += (i ? ", " : "") + string(v[i]);
  return out + "]";
}

std::string JsonWriter::matrix(const Eigen::MatrixXd& m, int indent) {
  if (m.rows() == 0) return "[]";
  const std::string pad(static_cast<std::size_t>(indent), ' ');
  std::string out = "[\n";
  for (Eigen::Index r = 0; r < m.rows(); ++r) {
    out += pad + "  " + array(Eigen::VectorXd(m.row(r).transpose()));
    out += r + 1 < m.rows() ? ",\n" : "\n";
  }
  return out + pad + "]";
}

JsonObject& JsonObject::add(const std::string& key, const std::string& json_value) {
  members_.emplace_back(key, json_value);
  return *this;
}

std::string JsonObject::str() const {
  std::string out = "{\n";
  for (std::size_t i = 0; i < members_.size(); ++i) {
    out += "  " + JsonWriter::string(members_[i].first) + ": " + members_[i].second;
    out += i + 1 < members_.size() ? ",\n" : "\n";
  }
  return out + "}\n";
}

std::string JsonObject::inlineStr() const {
  std::string out = "{";
  for (std::size_t i = 0; i < members_.size(); ++i)
    out += (i ? ", " : "") + JsonWriter::string(members_[i].first) + ": " + members_[i].second;
  return out + "}";
}

}  // namespace exosim
