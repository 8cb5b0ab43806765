// exosim — rules → symbols: every element of `exosim equations` is the element rule of
// include/exodyn/rules/ (the library's own kernels) evaluated on the symbolic scalar
// (symbolic.hpp), with symbols for the parameters, coordinates and mass coefficients.
// What stays here is presentation: which symbol each argument is, the labels, the Δ = 0
// simplification of the diagonal elements (expr::simplify), and the equations written out.
#include <algorithm>

#include <exodyn/rules.hpp>

#include "equations_internal.hpp"

namespace exosim {
namespace equations_detail {

namespace {

namespace rules = exodyn::rules;
using S = Symbolic;
using expr::Kind;

static_assert(int(kD) == int(rules::kD) && int(kE) == int(rules::kE) && int(kG) == int(rules::kG) &&
                  int(kH) == int(rules::kH) && int(kF) == int(rules::kF),
              "the printer's velocity matrices are numbered as the rules' VelocityMatrix");
static_assert(kPhi == 0 && kPsi == 1 && kLen == 2, "rows and columns (φ, ψ, l) as in the rules' blocks");

S symbol(Sym s, int link = 0) { return S::symbol(s, link); }

/// The distal masses Σ_{k ∈ desc(i)} m_k of M1, M2 in increasing link order (presentation:
/// rules::distalMasses sums child by child, which is that order for chains and for trees
/// whose subtrees are contiguous, but not for one such as --parents 0,1,1,2).
S byLink(const S& sum) {
  const Ex& e = sum.ex();
  if (e->kind != Kind::Add) return sum;
  std::vector<Ex> terms = e->args;
  std::stable_sort(terms.begin(), terms.end(), [](const Ex& a, const Ex& b) {
    return a->kind == Kind::Symbol && b->kind == Kind::Symbol && a->link < b->link;
  });
  return S(expr::add(terms));
}

/// A diagonal (Δ = 0) element: the rule's value, simplified for printing.
Element diagonal(const S& value, const std::string& rule) { return {expr::simplify(value.ex()), rule}; }

class Builder {
 public:
  explicit Builder(const EquationsSystem& s) : s_(s), n_(s.nlinks()) {}

  Equations build() const {
    Equations eq;
    eq.n = n_;
    const auto parent = [this](int k) { return s_.parents[static_cast<std::size_t>(k)]; };
    // M1, M2: the mass coefficients in closed form.
    std::vector<S> distal(static_cast<std::size_t>(n_));
    rules::distalMasses(n_, parent, [](int k) { return symbol(Sym::Mass, k); }, distal);
    for (int i = 0; i < n_; ++i) {
      const S m = symbol(Sym::Mass, i), ratio = symbol(Sym::ComRatio, i), d = byLink(distal[i]);
      eq.mu_diag.push_back({rules::muDiag(m, ratio, d).ex(), "M1"});
      eq.gamma.push_back({rules::gamma(m, ratio, d).ex(), "M2"});
    }
    const Grid zeros(static_cast<std::size_t>(n_),
                     std::vector<Element>(static_cast<std::size_t>(n_), Element{expr::num(0), ""}));
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 3; ++c) eq.mass[r][c] = zeros;
      for (int v = 0; v < 5; ++v) eq.vel[v][r] = zeros;
    }
    for (int i = 0; i < n_; ++i)
      for (int j = 0; j < n_; ++j) {
        // μ_ij (M1, M2): μ_ii, γ of the deeper link for an ancestor pair, none across branches.
        const rules::MuRef ref = rules::muRef(parent, i, j);
        if (ref.kind == rules::MuRef::Kind::None) continue;
        const S mu = symbol(ref.kind == rules::MuRef::Kind::Diagonal ? Sym::MuDiag : Sym::Gamma, ref.link);
        if (i == j)
          diagonalBlock(eq, i, mu);
        else
          coupledBlock(eq, i, j, mu);
      }
    for (int i = 0; i < n_; ++i) {
      const rules::LinkTerms<S> g = gravity(i);
      eq.gravity[kPhi].push_back({g.phi.ex(), "G1"});
      eq.gravity[kPsi].push_back({g.psi.ex(), "G1"});
      eq.gravity[kLen].push_back({g.length.ex(), "G1"});
      // S1, S2: only on elastic links (a prescribed length has no spring or damper in the system).
      const bool free_length = !s_.prescribed[i];
      const S spring = s_.spring[i] && free_length
                           ? rules::springForce(symbol(Sym::Stiffness, i), len(i), symbol(Sym::RestLength, i))
                           : S(0);
      const S damper = s_.damper[i] && free_length
                           ? rules::damperForce(symbol(Sym::Damping, i), symbol(Sym::LengthRate, i))
                           : S(0);
      eq.spring.push_back({spring.ex(), "S1"});
      eq.damper.push_back({damper.ex(), "S2"});
    }
    writeOut(eq);
    return eq;
  }

 private:
  static S cpsi(int i) { return cos(symbol(Sym::Psi, i)); }
  static S spsi(int i) { return sin(symbol(Sym::Psi, i)); }
  static S len(int i) { return symbol(Sym::Length, i); }

  /// The link's own blocks: M3 (rules::massDiagonal) and the velocity rules V1–V15 at j = i
  /// (cos Δ = 1, sin Δ = 0) with the rotary terms C2: −κ_i in G(φ_i), +κ_i in D(ψ_i).
  void diagonalBlock(Equations& eq, int i, const S& mu) const {
    const S inertia = symbol(Sym::Inertia, i);
    const S li = len(i), ci = cpsi(i), si = spsi(i);
    const rules::MassDiagonal<S> m = rules::massDiagonal(mu, inertia, li, ci);
    const S diag[3] = {m.phi, m.psi, m.length};
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c)
        eq.mass[r][c][i][i] = r == c ? diagonal(diag[r], "M3") : Element{expr::num(0), "M3"};
    rules::VelocityBlock<S> v = rules::velocityBlock(mu, li, ci, si, li, ci, si, S(1), S(0));
    const S kappa = rules::rotaryCoefficient(inertia, ci, si);
    v.v[kPhi][kG] = -kappa + v.v[kPhi][kG];
    v.v[kPsi][kD] = kappa + v.v[kPsi][kD];
    for (int r = 0; r < 3; ++r)
      for (int k = 0; k < 5; ++k) {
        std::string rule = rules::velocityRuleLabel(r, k);
        if ((r == kPhi && k == kG) || (r == kPsi && k == kD)) rule += ", C2";
        eq.vel[k][r][i][i] = diagonal(v.v[r][k], rule);
      }
  }

  /// Links i ≠ j coupled by μ = μ_ij: M4–M9 and V1–V15 with Δ = φ_i − φ_j.
  void coupledBlock(Equations& eq, int i, int j, const S& mu) const {
    const S li = len(i), ci = cpsi(i), si = spsi(i), lj = len(j), cj = cpsi(j), sj = spsi(j);
    const S delta = symbol(Sym::Phi, i) - symbol(Sym::Phi, j);
    const S cd = cos(delta), sd = sin(delta);
    const rules::Block3<S> m = rules::massBlock(mu, li, ci, si, lj, cj, sj, cd, sd);
    const rules::VelocityBlock<S> v = rules::velocityBlock(mu, li, ci, si, lj, cj, sj, cd, sd);
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 3; ++c) eq.mass[r][c][i][j] = {m.m[r][c].ex(), rules::massRuleLabel(r, c)};
      for (int k = 0; k < 5; ++k) eq.vel[k][r][i][j] = {v.v[r][k].ex(), rules::velocityRuleLabel(r, k)};
    }
  }

  /// G1 with the frame K1 and the gravity vector in symbols (0 components are the integer 0).
  rules::LinkTerms<S> gravity(int i) const {
    rules::Vec3<S> g{S(0), S(0), S(0)};
    if (s_.gravity.kind == SymbolicGravity::Kind::Axis) {
      const S g0 = symbol(Sym::Gravity);
      g[static_cast<std::size_t>(s_.gravity.axis)] = s_.gravity.sign > 0 ? g0 : -g0;
    } else if (s_.gravity.kind == SymbolicGravity::Kind::Vector) {
      g = {symbol(Sym::GravityX), symbol(Sym::GravityY), symbol(Sym::GravityZ)};
    }
    const S phi = symbol(Sym::Phi, i);
    const rules::Frame<S> f = rules::frame(cos(phi), sin(phi), cpsi(i), spsi(i));
    return rules::gravityTerms(symbol(Sym::Gamma, i), len(i), cpsi(i), g, f);
  }

  /// The rate product that multiplies velocity matrix v in column j in the matrix form
  /// (docs/model.md §4.3), with its factor 2.
  static Ex rateProduct(int v, int j) {
    const Symbolic fd = Symbolic::symbol(Sym::PhiRate, j), pd = Symbolic::symbol(Sym::PsiRate, j),
                   ld = Symbolic::symbol(Sym::LengthRate, j);
    return exodyn::rules::rateProducts(fd, pd, ld).p[v].ex();
  }

  /// The equations written out: M q̈ (own block first, as (13)–(15) order them), then the
  /// velocity terms in the order of the seed's (8)–(10), then gravity, spring, damper.
  void writeOut(Equations& eq) const {
    static const Coord acc_order[3][3] = {{kPhi, kPsi, kLen}, {kPsi, kPhi, kLen}, {kLen, kPhi, kPsi}};
    static const Rate rate_order[5] = {kD, kE, kH, kF, kG};
    static const Sym acc_sym[3] = {Sym::PhiAcc, Sym::PsiAcc, Sym::LengthAcc};
    for (int r = 0; r < 3; ++r)
      for (int i = 0; i < n_; ++i) {
        std::vector<Ex> t;
        for (Coord c : acc_order[r])
          for (int j = 0; j < n_; ++j) t.push_back(expr::mul({eq.mass[r][c][i][j].value, expr::sym(acc_sym[c], j)}));
        for (Rate v : rate_order)
          for (int j = 0; j < n_; ++j) t.push_back(expr::mul({eq.vel[v][r][i][j].value, rateProduct(v, j)}));
        t.push_back(eq.gravity[r][i].value);
        if (r == kLen) {
          t.push_back(eq.spring[i].value);
          t.push_back(eq.damper[i].value);
        }
        eq.lhs[r].push_back(expr::add(t));
        eq.rhs[r].push_back(expr::sym(r == kPhi   ? Sym::TorquePhi
                                      : r == kPsi ? Sym::TorquePsi
                                      : s_.prescribed[i] ? Sym::LengthForce
                                                         : Sym::AxialForce,
                                      i));
      }
  }

  const EquationsSystem& s_;
  int n_;
};

}  // namespace

Equations buildEquations(const EquationsSystem& system) { return Builder(system).build(); }

}  // namespace equations_detail
}  // namespace exosim
