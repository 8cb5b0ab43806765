// exodyn — the n-link model: links, topology, gravity (docs/model.md §1).
#pragma once

#include <Eigen/Core>

#include <cstddef>
#include <string>
#include <utility>
#include <vector>

#include "exodyn/rules/mass.hpp"

namespace exodyn {

/// Compile-time size helpers: 3 generalized coordinates per link (φ, ψ, l).
constexpr int dofsOf(int links) { return links == Eigen::Dynamic ? Eigen::Dynamic : 3 * links; }

/// Parent index of a link attached to the fixed point O.
constexpr int kBase = -1;

/// One rod of variable length (docs/model.md §1). All quantities in SI units.
template <typename Scalar>
struct LinkTpl {
  std::string name;
  int parent = kBase;           ///< index of the parent link (earlier in the list), or kBase
  Scalar mass{1};               ///< m_i > 0 [kg]
  Scalar inertia{0};            ///< I_i >= 0, transverse, about the COM [kg m^2]
  Scalar com_ratio{0.5};        ///< n_i in [0, 1]: the COM lies at n_i l_i from the proximal joint
  Scalar rest_length{1};        ///< l0_i > 0 [m]
  Scalar stiffness{0};          ///< k_i >= 0, axial [N/m]
  Scalar damping{0};            ///< c_i >= 0, axial viscous [N s/m]

  template <typename NewScalar>
  LinkTpl<NewScalar> cast() const {
    LinkTpl<NewScalar> o;
    o.name = name;
    o.parent = parent;
    o.mass = NewScalar(mass);
    o.inertia = NewScalar(inertia);
    o.com_ratio = NewScalar(com_ratio);
    o.rest_length = NewScalar(rest_length);
    o.stiffness = NewScalar(stiffness);
    o.damping = NewScalar(damping);
    return o;
  }
};

/// The immutable description of a rod system (Pinocchio-style: algorithms take a
/// const Model and a mutable Data workspace).
///
/// Links are stored in topological order: a link's parent always precedes it.
/// Mutation goes through addLink / setLink / setGravity, which keep the derived
/// mass coefficients (docs/model.md §2) up to date.
///
/// `N` is the number of links when known at compile time (fixed-size Data), or
/// Eigen::Dynamic.
template <typename Scalar_, int N = Eigen::Dynamic>
class ModelTpl {
 public:
  using Scalar = Scalar_;
  using Link = LinkTpl<Scalar>;
  using Vector3 = Eigen::Matrix<Scalar, 3, 1>;
  static constexpr int Links = N;
  static constexpr int Dofs = dofsOf(N);

  ModelTpl() : gravity_(Scalar(0), Scalar(0), Scalar(-9.81)) {}

  /// Appends a link; returns its index. The parent must be kBase or an earlier
  /// index — anything else is kept as given and reported by validate().
  int addLink(const Link& link) {
    links_.push_back(link);
    refresh();
    return static_cast<int>(links_.size()) - 1;
  }

  /// Appends the links of `links` with one update of the coefficients: O(n) in all, where
  /// n calls of addLink (each updating them, O(n)) take O(n²).
  void addLinks(const std::vector<Link>& links) {
    links_.insert(links_.end(), links.begin(), links.end());
    refresh();
  }

  void setLink(int i, const Link& link) {
    links_.at(static_cast<std::size_t>(i)) = link;
    refresh();
  }

  void setGravity(const Vector3& g) { gravity_ = g; }

  int nlinks() const { return static_cast<int>(links_.size()); }
  int nq() const { return 3 * nlinks(); }
  const Link& link(int i) const { return links_[static_cast<std::size_t>(i)]; }
  const std::vector<Link>& links() const { return links_; }
  int parent(int i) const { return links_[static_cast<std::size_t>(i)].parent; }
  const Vector3& gravity() const { return gravity_; }

  /// Index of link i's coordinates in q (block order of eqs. (13)–(15)).
  int idxPhi(int i) const { return i; }
  int idxPsi(int i) const { return nlinks() + i; }
  int idxLength(int i) const { return 2 * nlinks() + i; }

  /// True when `a` is a strict ancestor of `j` (a lies on the path from j to O).
  bool isAncestor(int a, int j) const { return rules::isAncestor(parentOf(), a, j); }

  /// Σ m_k over the strict descendants of link i (the links distal to it).
  const Scalar& distalMass(int i) const { return distal_mass_[static_cast<std::size_t>(i)]; }
  /// μ_ii = m_i n_i² + Σ_{k ∈ desc(i)} m_k (docs/model.md §2, rule M1).
  const Scalar& muDiag(int i) const { return mu_diag_[static_cast<std::size_t>(i)]; }
  /// γ_i = m_i n_i + Σ_{k ∈ desc(i)} m_k: μ_aj = γ_j for every ancestor a of j (rule M2),
  /// and the first-moment coefficient of gravity (rule G1).
  const Scalar& gamma(int i) const { return gamma_[static_cast<std::size_t>(i)]; }

  /// μ_ij of docs/model.md §2 for any pair (0 for links on different branches).
  Scalar mu(int i, int j) const {
    const rules::MuRef r = rules::muRef(parentOf(), i, j);
    switch (r.kind) {
      case rules::MuRef::Kind::Diagonal: return muDiag(r.link);
      case rules::MuRef::Kind::Gamma: return gamma(r.link);
      default: return Scalar(0);
    }
  }

  template <typename NewScalar>
  ModelTpl<NewScalar, N> cast() const {
    ModelTpl<NewScalar, N> o;
    for (const Link& l : links_) o.addLink(l.template cast<NewScalar>());
    o.setGravity(gravity_.template cast<NewScalar>());
    return o;
  }

 private:
  /// Parent index if it is a valid earlier link, else kBase (guards invalid input).
  int parentOrBase(int i) const {
    const int p = links_[static_cast<std::size_t>(i)].parent;
    return (p >= 0 && p < i) ? p : kBase;
  }
  /// The topology as the rules (rules/mass.hpp) read it.
  auto parentOf() const {
    return [this](int k) { return parentOrBase(k); };
  }

  /// The mass coefficients M1, M2 from the parameters (docs/model.md §2).
  void refresh() {
    const std::size_t n = links_.size();
    distal_mass_.assign(n, Scalar(0));
    mu_diag_.assign(n, Scalar(0));
    gamma_.assign(n, Scalar(0));
    rules::distalMasses(static_cast<int>(n), parentOf(),
                        [this](int k) { return links_[static_cast<std::size_t>(k)].mass; },
                        distal_mass_);
    for (std::size_t i = 0; i < n; ++i) {
      const Link& L = links_[i];
      mu_diag_[i] = rules::muDiag(L.mass, L.com_ratio, distal_mass_[i]);
      gamma_[i] = rules::gamma(L.mass, L.com_ratio, distal_mass_[i]);
    }
  }

  std::vector<Link> links_;
  Vector3 gravity_;
  std::vector<Scalar> distal_mass_, mu_diag_, gamma_;
};

using Model = ModelTpl<double>;
using Link = LinkTpl<double>;

/// The model with the axial spring and damper of the links flagged in `prescribed` removed:
/// a prescribed length's force is the whole axial force, an output (docs/simulation.md §2.1;
/// the simulator and MotionInverse). A shorter `prescribed` leaves the rest as they are.
template <typename Scalar, int N>
ModelTpl<Scalar, N> withoutPrescribedSprings(const ModelTpl<Scalar, N>& model, const std::vector<bool>& prescribed) {
  ModelTpl<Scalar, N> m = model;
  for (int i = 0; i < m.nlinks() && i < static_cast<int>(prescribed.size()); ++i)
    if (prescribed[static_cast<std::size_t>(i)]) {
      LinkTpl<Scalar> L = m.link(i);
      L.stiffness = Scalar(0);
      L.damping = Scalar(0);
      m.setLink(i, L);
    }
  return m;
}

}  // namespace exodyn
