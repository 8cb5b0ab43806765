// exodyn — model validation: parameter ranges, topology, and a mass matrix that is
// singular in every pose (docs/model.md §9).
#pragma once

#include <Eigen/Eigenvalues>

#include <charconv>
#include <cmath>
#include <set>
#include <sstream>
#include <string>
#include <type_traits>
#include <vector>

#include "exodyn/data.hpp"
#include "exodyn/mass_matrix.hpp"
#include "exodyn/model.hpp"

namespace exodyn {

/// One problem found by validate(). `link` is the 0-based link index, or -1 for the model
/// as a whole; `field` is the parameter's name as in LinkTpl and in the YAML config
/// ("mass", "com_ratio", "parent", ..., or "links" / "gravity" at model level).
struct ModelIssue {
  enum class Kind { Range, Topology, Singular };
  int link = -1;
  std::string field;
  std::string message;  ///< what is wrong, without the link's label
  std::string label;    ///< "link 2 'shank'" (1-based, with its name), empty at model level
  Kind kind = Kind::Range;  ///< a parameter's value, the topology/names, or a singular mass matrix

  /// "link 2 'shank': mass must be > 0 [kg], found -1"
  std::string full() const { return label.empty() ? message : label + ": " + message; }
};

namespace detail {

inline std::string linkLabel(int i, const std::string& name) {
  std::ostringstream s;
  s << "link " << (i + 1);
  if (!name.empty()) s << " '" << name << "'";
  return s.str();
}

/// The shortest text that reads back as the same double.
inline std::string fmt(double v) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

/// Smallest eigenvalue of D^{-1/2} M D^{-1/2} (D = diag M) at a fixed generic pose, and the
/// corresponding eigenvector; the scaling makes the test independent of units.
template <typename Scalar, int N>
Scalar scaledMinEigen(const ModelTpl<Scalar, N>& model, int pose, Eigen::VectorXd* null) {
  DataTpl<Scalar, N> data(model);
  const int n = model.nlinks();
  typename DataTpl<Scalar, N>::VectorQ q(3 * n);
  for (int i = 0; i < n; ++i) {
    q[model.idxPhi(i)] = Scalar(0.37 + (0.91 + 0.4 * pose) * i);
    q[model.idxPsi(i)] = Scalar(0.21 + 0.13 * ((i + 2 * pose) % 5) - 0.9 * pose);
    q[model.idxLength(i)] = model.link(i).rest_length;
  }
  massMatrix(model, data, q);
  Eigen::MatrixXd M = data.M.template cast<double>();
  Eigen::VectorXd d = M.diagonal();
  for (int k = 0; k < d.size(); ++k) {
    if (!(d[k] > 0)) {  // a zero diagonal element: that coordinate has no inertia at all
      if (null) *null = Eigen::VectorXd::Unit(d.size(), k);
      return Scalar(0);
    }
    d[k] = 1.0 / std::sqrt(d[k]);
  }
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(d.asDiagonal() * M * d.asDiagonal());
  if (null) *null = es.eigenvectors().col(0);
  return Scalar(es.eigenvalues()[0]);
}

}  // namespace detail

/// Checks a model; returns every problem found (empty when the model is usable).
/// Algorithms assume a model that passes.
template <typename Scalar, int N>
std::vector<ModelIssue> validate(const ModelTpl<Scalar, N>& model) {
  static_assert(std::is_floating_point<Scalar>::value,
                "validate() works on a double or float model; cast<>() an AD model's source");
  std::vector<ModelIssue> out;
  const int n = model.nlinks();
  if (N != Eigen::Dynamic && n != N) {
    out.push_back({-1, "links", "the model has " + std::to_string(n) + " links, its type fixes " +
                                    std::to_string(N), "", ModelIssue::Kind::Topology});
    return out;
  }
  if (n == 0) {
    out.push_back({-1, "links", "the model has no links", "", ModelIssue::Kind::Topology});
    return out;
  }
  for (int k = 0; k < 3; ++k)
    if (!std::isfinite(double(model.gravity()[k])))
      out.push_back({-1, "gravity", "gravity must be finite, found " +
                                        detail::fmt(double(model.gravity()[k])), ""});
  std::set<std::string> names;
  for (int i = 0; i < n; ++i) {
    const auto& L = model.link(i);
    const std::string who = detail::linkLabel(i, L.name);
    if (!L.name.empty() && !names.insert(L.name).second)
      out.push_back({i, "name", "duplicate link name '" + L.name + "'", who,
                     ModelIssue::Kind::Topology});
    if (L.parent != kBase && (L.parent < 0 || L.parent >= i))
      out.push_back({i, "parent", "parent must be the base or an earlier link, found " +
                                      (L.parent >= 0 && L.parent < n
                                           ? detail::linkLabel(L.parent, model.link(L.parent).name)
                                           : "index " + std::to_string(L.parent)),
                      who, ModelIssue::Kind::Topology});
    auto check = [&](const char* field, Scalar v, bool ok, const char* range, const std::string& unit) {
      if (!std::isfinite(double(v)))
        out.push_back({i, field, std::string(field) + " must be a finite number, found " +
                                     detail::fmt(double(v)), who});
      else if (!ok)
        out.push_back({i, field, std::string(field) + " must be " + range + (unit.empty() ? "" : " " + unit) +
                                     ", found " + detail::fmt(double(v)), who});
    };
    check("mass", L.mass, L.mass > 0, "> 0", "[kg]");
    check("inertia", L.inertia, L.inertia >= 0, ">= 0", "[kg m^2]");
    check("com_ratio", L.com_ratio, L.com_ratio >= 0 && L.com_ratio <= 1, "in [0, 1]", "");
    check("rest_length", L.rest_length, L.rest_length > 0, "> 0", "[m]");
    check("stiffness", L.stiffness, L.stiffness >= 0, ">= 0", "[N/m]");
    check("damping", L.damping, L.damping >= 0, ">= 0", "[N s/m]");
  }
  if (!out.empty()) return out;  // the mass matrix test needs sound parameters

  // A leaf-like link with μ_ii = 0 (com_ratio 0 and nothing distal) has no axial inertia.
  bool named = false;
  for (int i = 0; i < n; ++i)
    if (!(model.muDiag(i) > 0)) {
      out.push_back({i, "com_ratio",
                     "com_ratio 0 with no links distal to it leaves its length without inertia: "
                     "the mass matrix is singular in every pose",
                     detail::linkLabel(i, model.link(i).name), ModelIssue::Kind::Singular});
      named = true;
    }
  if (named) return out;
  // Otherwise: singular at two unrelated generic poses means singular everywhere
  // (the determinant is analytic in q); report the links the null vector involves.
  Eigen::VectorXd null;
  const double tol = 1e-10;
  if (double(detail::scaledMinEigen(model, 0, nullptr)) < tol &&
      double(detail::scaledMinEigen(model, 1, &null)) < tol) {
    std::string involved;
    for (int i = 0; i < n; ++i) {
      const double w = std::abs(null[model.idxPhi(i)]) + std::abs(null[model.idxPsi(i)]) +
                       std::abs(null[model.idxLength(i)]);
      if (w > 1e-6) involved += (involved.empty() ? "" : ", ") + detail::linkLabel(i, model.link(i).name);
    }
    out.push_back({-1, "links",
                   "the mass matrix is singular in every pose (a motion of " + involved +
                       " moves no mass: check com_ratio 0 together with inertia 0)",
                   "", ModelIssue::Kind::Singular});
  }
  return out;
}

}  // namespace exodyn
