// exodyn — model validation: parameter ranges, topology, and a mass matrix that is
// singular in every pose (docs/model.md §9).
#pragma once

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>
#include <string>
#include <type_traits>
#include <vector>

#include "exodyn/data.hpp"
#include "exodyn/mass_matrix.hpp"
#include "exodyn/model.hpp"
#include "exodyn/names.hpp"

namespace exodyn {

/// One problem found by validate(). `link` is the 0-based link index, or -1 for the model
/// as a whole; `field` is the parameter's name as in LinkTpl and in the YAML config
/// ("mass", "com_ratio", "parent", ..., or "links" / "gravity" at model level).
///
/// When a field violates a constraint, the issue says which and what was found, so that a
/// front end can phrase it its own way without parsing `message`:
/// message = field + " " + requirement() + ", found " + found.
struct ModelIssue {
  enum class Kind { Range, Topology, Singular };
  int link = -1;
  std::string field;
  std::string message;  ///< what is wrong, without the link's label
  std::string label;    ///< "link 2 'shank'" (1-based, with its name), empty at model level
  Kind kind = Kind::Range;  ///< a parameter's value, the topology/names, or a singular mass matrix
  /// What the field must be: "> 0", ">= 0", "in [0, 1]", "a finite number", "finite",
  /// "the base or an earlier link". Empty for an issue that is no violated constraint
  /// (a duplicate name, the link count, a singular mass matrix).
  std::string constraint;
  std::string unit;   ///< the constraint's unit, "[kg]", ...; empty if none
  std::string found;  ///< what was found, as text: "-1", "nan", "link 3 'foot'", "index 7"
  bool has_value = false;  ///< the found value is a number, `value`
  double value = 0.0;
  int component = -1;  ///< the component of a vector field (gravity: 0, 1, 2), else -1

  /// "must be > 0 [kg]" (empty if no constraint is set).
  std::string requirement() const {
    if (constraint.empty()) return "";
    return "must be " + constraint + (unit.empty() ? "" : " " + unit);
  }
  /// "link 2 'shank': mass must be > 0 [kg], found -1"
  std::string full() const { return label.empty() ? message : label + ": " + message; }
};

namespace detail {

/// The regularity check of docs/model.md §9 ("scaled pivot test"), O(n) at one generic pose:
/// the rod-system matrix K' of factorMass (rule O1, distal-point coordinates; M = Bᵀ K B with
/// B invertible away from cos ψ = 0 and l = 0) is factored leaves to root (rule O2), and each
/// 3×3 pivot D_i is measured by its smallest eigenvalue relative to the mean diagonal of its
/// block of K' before elimination (both in kg, so the ratio is unit-free). Returns the
/// smallest ratio; 0 when a block of K' is zero. When the first pivot found below `tol`
/// (leaves to root) is, `involved` gets the links whose rod moves in the null motion: the null
/// vector w of D_k carried into k's subtree by back substitution (v_c = −D_c⁻¹ C_c v_parent),
/// zero elsewhere. K' is positive semidefinite, so this padded vector is an exact null
/// vector of K' (xᵀ K' x = 0 implies K' x = 0), hence of M.
template <typename Scalar, int N>
double scaledMinPivot(const ModelTpl<Scalar, N>& model, int pose, double tol,
                      std::vector<int>* involved) {
  using Matrix3 = Eigen::Matrix3d;
  DataTpl<Scalar, N> data(model, DenseWorkspace::OnDemand);
  const int n = model.nlinks();
  typename DataTpl<Scalar, N>::VectorQ q(3 * n);
  for (int i = 0; i < n; ++i) {
    q[model.idxPhi(i)] = Scalar(0.37 + (0.91 + 0.4 * pose) * i);
    q[model.idxPsi(i)] = Scalar(0.21 + 0.13 * ((i + 2 * pose) % 5) - 0.9 * pose);
    q[model.idxLength(i)] = model.link(i).rest_length;
  }
  computeFrames(model, data, q);
  // O1: the blocks of K' (as in factorMass), in double.
  std::vector<Matrix3> D(static_cast<std::size_t>(n), Matrix3::Zero()),
      C(static_cast<std::size_t>(n), Matrix3::Zero());
  for (int i = 0; i < n; ++i) {
    const auto& L = model.link(i);
    const double l = double(data.length[i]);
    const Eigen::Vector3d u = data.u.col(i).template cast<double>();
    const Matrix3 P = double(L.inertia) / (l * l) * (Matrix3::Identity() - u * u.transpose());
    const double nn = double(L.com_ratio), mm = double(L.mass), rest = 1.0 - nn;
    D[std::size_t(i)] += P;
    D[std::size_t(i)].diagonal().array() += mm * nn * nn;
    const int p = model.parent(i);
    if (p != kBase) {
      D[std::size_t(p)] += P;
      D[std::size_t(p)].diagonal().array() += mm * rest * rest;
      C[std::size_t(i)] = -P;
      C[std::size_t(i)].diagonal().array() += mm * nn * rest;
    }
  }
  std::vector<double> scale(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) scale[std::size_t(i)] = D[std::size_t(i)].trace() / 3;
  // O2 with the pivots kept (D[i] becomes D_i), and their inverses.
  std::vector<Matrix3> inv(static_cast<std::size_t>(n), Matrix3::Zero());
  double worst = std::numeric_limits<double>::infinity();
  for (int i = n - 1; i >= 0; --i) {
    const std::size_t k = std::size_t(i);
    Eigen::SelfAdjointEigenSolver<Matrix3> es;
    es.computeDirect(D[k]);
    const double ratio = scale[k] > 0 ? std::max(0.0, es.eigenvalues()[0]) / scale[k] : 0.0;
    worst = std::min(worst, ratio);
    if (ratio < tol) {
      if (involved) {
        // The null motion in distal-point velocities v, then the rods r_c = v_c − v_parent.
        std::vector<Eigen::Vector3d> v(static_cast<std::size_t>(n), Eigen::Vector3d::Zero());
        std::vector<char> in(static_cast<std::size_t>(n), 0);
        v[k] = es.eigenvectors().col(0);
        in[k] = 1;
        for (int c = i + 1; c < n; ++c) {
          const int p = model.parent(c);
          if (p == kBase || !in[std::size_t(p)]) continue;
          in[std::size_t(c)] = 1;
          v[std::size_t(c)] = -(inv[std::size_t(c)] * (C[std::size_t(c)] * v[std::size_t(p)]));
        }
        std::vector<double> rod(static_cast<std::size_t>(n), 0.0);
        double big = 0;
        for (int c = i; c < n; ++c) {
          if (!in[std::size_t(c)]) continue;
          const int p = model.parent(c);
          const Eigen::Vector3d r =
              v[std::size_t(c)] - (p != kBase && in[std::size_t(p)] ? v[std::size_t(p)] : Eigen::Vector3d::Zero());
          rod[std::size_t(c)] = r.norm();
          big = std::max(big, rod[std::size_t(c)]);
        }
        involved->clear();
        for (int c = 0; c < n; ++c)
          if (rod[std::size_t(c)] > 1e-6 * big) involved->push_back(c);
      }
      return 0.0;  // a singular pivot: no inverse to carry on with
    }
    inv[k] = D[k].inverse();
    const int p = model.parent(i);
    if (p != kBase) D[std::size_t(p)] -= C[k] * inv[k] * C[k];
  }
  return worst;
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
  // An issue with its message; the constraint fields are left for `violated` to fill.
  auto plain = [&](int link, const std::string& field, std::string message,
                   ModelIssue::Kind kind) -> ModelIssue& {
    ModelIssue issue;
    issue.link = link;
    issue.field = field;
    issue.message = std::move(message);
    issue.label = link >= 0 ? linkLabel(link, model.link(link).name) : "";
    issue.kind = kind;
    out.push_back(std::move(issue));
    return out.back();
  };
  // A violated constraint on a field, with its message built from the parts.
  auto violated = [&](int link, const std::string& field, std::string constraint, std::string unit,
                      std::string found, bool has_value, double value, ModelIssue::Kind kind,
                      int component = -1) {
    ModelIssue& issue = plain(link, field, "", kind);
    issue.constraint = std::move(constraint);
    issue.unit = std::move(unit);
    issue.found = std::move(found);
    issue.has_value = has_value;
    issue.value = value;
    issue.component = component;
    issue.message = field + " " + issue.requirement() + ", found " + issue.found;
  };
  auto number = [&](int link, const char* field, double v, const char* constraint,
                    const char* unit, int component = -1) {
    violated(link, field, constraint, unit, numberText(v), true, v, ModelIssue::Kind::Range,
             component);
  };
  if (N != Eigen::Dynamic && n != N) {
    plain(-1, "links", "the model has " + std::to_string(n) + " links, its type fixes " + std::to_string(N),
          ModelIssue::Kind::Topology);
    return out;
  }
  if (n == 0) {
    plain(-1, "links", "the model has no links", ModelIssue::Kind::Topology);
    return out;
  }
  for (int k = 0; k < 3; ++k)
    if (!std::isfinite(double(model.gravity()[k])))
      number(-1, "gravity", double(model.gravity()[k]), "finite", "", k);
  std::set<std::string> names;
  for (int i = 0; i < n; ++i) {
    const auto& L = model.link(i);
    if (!L.name.empty() && !names.insert(L.name).second)
      plain(i, "name", "duplicate link name '" + L.name + "'", ModelIssue::Kind::Topology);
    if (L.parent != kBase && (L.parent < 0 || L.parent >= i))
      violated(i, "parent", "the base or an earlier link", "",
               L.parent >= 0 && L.parent < n ? linkLabel(L.parent, model.link(L.parent).name)
                                             : "index " + std::to_string(L.parent),
               false, 0.0, ModelIssue::Kind::Topology);
    auto check = [&](const char* field, Scalar v, bool ok, const char* range, const char* unit) {
      if (!std::isfinite(double(v)))
        number(i, field, double(v), "a finite number", "");
      else if (!ok)
        number(i, field, double(v), range, unit);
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
      plain(i, "com_ratio",
            "com_ratio 0 with no links distal to it leaves its length without inertia: "
            "the mass matrix is singular in every pose",
            ModelIssue::Kind::Singular);
      named = true;
    }
  if (named) return out;
  // Otherwise: singular at two unrelated generic poses means singular everywhere
  // (the determinant is analytic in q); report the links of the null motion (§9, the scaled
  // pivot test, O(n)).
  std::vector<int> null_links;
  const double tol = 1e-10;
  if (detail::scaledMinPivot(model, 0, tol, nullptr) < tol &&
      detail::scaledMinPivot(model, 1, tol, &null_links) < tol) {
    std::string involved;
    for (int i : null_links) involved += (involved.empty() ? "" : ", ") + linkLabel(i, model.link(i).name);
    plain(-1, "links",
          "the mass matrix is singular in every pose (a motion of " + involved +
              " moves no mass: check com_ratio 0 together with inertia 0)",
          ModelIssue::Kind::Singular);
  }
  return out;
}

}  // namespace exodyn
