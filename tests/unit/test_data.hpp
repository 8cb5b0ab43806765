// Reading the reference data of tests/data (JSON, read with yaml-cpp).
#pragma once

#include <yaml-cpp/yaml.h>

#include <Eigen/Core>

#include <fstream>
#include <string>
#include <vector>

namespace exotest {

inline Eigen::VectorXd vec(const YAML::Node& n) {
  Eigen::VectorXd v(static_cast<Eigen::Index>(n.size()));
  for (std::size_t k = 0; k < n.size(); ++k) v[static_cast<Eigen::Index>(k)] = n[k].as<double>();
  return v;
}

inline Eigen::MatrixXd mat(const YAML::Node& n) {
  Eigen::MatrixXd m(static_cast<Eigen::Index>(n.size()), static_cast<Eigen::Index>(n[0].size()));
  for (std::size_t r = 0; r < n.size(); ++r) m.row(static_cast<Eigen::Index>(r)) = vec(n[r]).transpose();
  return m;
}

/// The file names listed in DIR/cases.txt (one a line; '#' comments).
inline std::vector<std::string> caseNames(const std::string& dir) {
  std::ifstream in(dir + "cases.txt");
  std::vector<std::string> names;
  for (std::string line; std::getline(in, line);)
    if (!line.empty() && line[0] != '#') names.push_back(line);
  return names;
}

}  // namespace exotest
