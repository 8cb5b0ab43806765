// Unit tests of the symbolic scalar of `exosim equations` (src/cli/symbolic.hpp): the
// simplifications its operators make, the diagonal's presentation pass, and the element rules
// of include/exodyn/rules/ evaluated on it against the same rules on double.
#include <catch2/catch.hpp>

#include <cmath>
#include <map>
#include <random>
#include <string>
#include <utility>

#include <exodyn/rules.hpp>

#include "equations_internal.hpp"
#include "symbolic.hpp"

using exosim::Symbolic;
using exosim::expr::Ex;
using exosim::expr::Kind;
using exosim::expr::Sym;

namespace {

namespace rules = exodyn::rules;

Symbolic var(Sym s, int link = 0) { return Symbolic::symbol(s, link); }

std::string text(const Ex& e) { return exosim::equations_detail::Printer(exosim::EquationsFormat::Text).print(e); }
std::string text(const Symbolic& s) { return text(s.ex()); }

/// The value of an expression with a value for every (symbol, link).
struct Values {
  std::map<std::pair<Sym, int>, double> v;
  std::mt19937 rng{7};

  double of(Sym s, int link) {
    auto [it, added] = v.emplace(std::make_pair(s, link), 0.0);
    if (added) it->second = std::uniform_real_distribution<double>(-1.5, 1.5)(rng);
    return it->second;
  }

  double eval(const Ex& e) {
    switch (e->kind) {
      case Kind::Int: return double(e->value);
      case Kind::Symbol: return of(e->sym, e->link);
      case Kind::Add: {
        double s = 0;
        for (const Ex& a : e->args) s += eval(a);
        return s;
      }
      case Kind::Mul: {
        double p = 1;
        for (const Ex& a : e->args) p *= eval(a);
        return p;
      }
      case Kind::Pow: return std::pow(eval(e->args[0]), e->exponent);
      case Kind::Cos: return std::cos(eval(e->args[0]));
      case Kind::Sin: return std::sin(eval(e->args[0]));
    }
    return NAN;
  }
};

}  // namespace

TEST_CASE("symbolic: the operators flatten, fold integers, merge powers and drop zeros") {
  const Symbolic m = var(Sym::Mass), n = var(Sym::ComRatio), l = var(Sym::Length);
  CHECK(text(m * n * n) == "m₁ n₁²");
  CHECK(text(Symbolic(2) * l * Symbolic(3) * m) == "6 m₁ l₁");  // coefficient first, fixed factor order
  CHECK(text(-m * l) == "−m₁ l₁");
  CHECK(text(-(-m)) == "m₁");
  CHECK(text(m - l) == "m₁ − l₁");
  CHECK((m - l).ex()->args[1]->kind == Kind::Mul);  // a − b is a + (−1)·b: signs print as written
  CHECK((m * Symbolic(0) * l).isZero());
  CHECK(text(m + Symbolic(0) + l * Symbolic(0)) == "m₁");
  CHECK(text(Symbolic(2) + Symbolic(3)) == "5");
  CHECK(text(Symbolic()) == "0");
  CHECK(text(m * (n + l)) == "m₁ (n₁ + l₁)");
  const Symbolic phi = var(Sym::Phi), psi = var(Sym::Psi);
  CHECK(text(cos(psi) * sin(phi) * cos(psi)) == "cos²ψ₁ sin φ₁");  // ψ before φ
  CHECK(text(cos(var(Sym::Phi, 0) - var(Sym::Phi, 1))) == "cos(φ₁ − φ₂)");
}

TEST_CASE("symbolic: the diagonal's presentation pass") {
  using exosim::expr::simplify;
  const Symbolic c = cos(var(Sym::Psi)), s = sin(var(Sym::Psi)), I = var(Sym::Inertia), mu = var(Sym::MuDiag),
                 l = var(Sym::Length);
  CHECK(simplify((s * c - c * s).ex())->kind == Kind::Int);  // like terms as multisets
  CHECK(text(simplify((mu * l * (s * s + c * c)).ex())) == "μ₁₁ l₁");
  CHECK(text(simplify((-mu * l * (c * c + s * s)).ex())) == "−μ₁₁ l₁");
  CHECK(text(simplify((-(I * c * s) - mu * l * l * c * s).ex())) == "−(I₁ + μ₁₁ l₁²) cos ψ₁ sin ψ₁");
  CHECK(text(simplify((I * c * s + mu * l * l * s * c).ex())) == "(I₁ + μ₁₁ l₁²) cos ψ₁ sin ψ₁");
  CHECK(text(simplify((I * c * c + mu * l * l * c * c).ex())) == "(I₁ + μ₁₁ l₁²) cos²ψ₁");
  CHECK(text(simplify((I + mu * l * l).ex())) == "I₁ + μ₁₁ l₁²");  // nothing in common: unchanged
  CHECK(text(simplify((Symbolic(2) * I * c + I * c).ex())) == "3 I₁ cos ψ₁");
}

TEST_CASE("symbolic: the element rules on Symbolic have the values of the same rules on double") {
  Values x;
  // Links 1 and 2, Δ = φ₁ − φ₂: every element of M4–M9 and V1–V15, and G1 along a general g.
  const Symbolic mu = var(Sym::Gamma, 1), l1 = var(Sym::Length, 0), l2 = var(Sym::Length, 1);
  const Symbolic c1 = cos(var(Sym::Psi, 0)), s1 = sin(var(Sym::Psi, 0)), c2 = cos(var(Sym::Psi, 1)),
                 s2 = sin(var(Sym::Psi, 1));
  const Symbolic delta = var(Sym::Phi, 0) - var(Sym::Phi, 1);
  const auto M = rules::massBlock(mu, l1, c1, s1, l2, c2, s2, cos(delta), sin(delta));
  const auto V = rules::velocityBlock(mu, l1, c1, s1, l2, c2, s2, cos(delta), sin(delta));
  const double dmu = x.of(Sym::Gamma, 1), dl1 = x.of(Sym::Length, 0), dl2 = x.of(Sym::Length, 1);
  const double p1 = x.of(Sym::Psi, 0), p2 = x.of(Sym::Psi, 1), d = x.of(Sym::Phi, 0) - x.of(Sym::Phi, 1);
  const auto Md = rules::massBlock(dmu, dl1, std::cos(p1), std::sin(p1), dl2, std::cos(p2), std::sin(p2),
                                   std::cos(d), std::sin(d));
  const auto Vd = rules::velocityBlock(dmu, dl1, std::cos(p1), std::sin(p1), dl2, std::cos(p2), std::sin(p2),
                                       std::cos(d), std::sin(d));
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) CHECK(x.eval(M.m[r][c].ex()) == Approx(Md.m[r][c]).margin(1e-14));
    for (int k = 0; k < 5; ++k) CHECK(x.eval(V.v[r][k].ex()) == Approx(Vd.v[r][k]).margin(1e-14));
  }
  // The diagonal with C2, before and after the presentation pass.
  const Symbolic mu11 = var(Sym::MuDiag, 0), I1 = var(Sym::Inertia, 0);
  auto Vdiag = rules::velocityBlock(mu11, l1, c1, s1, l1, c1, s1, Symbolic(1), Symbolic(0));
  const Symbolic kappa = rules::rotaryCoefficient(I1, c1, s1);
  Vdiag.v[0][rules::kG] = -kappa + Vdiag.v[0][rules::kG];
  Vdiag.v[1][rules::kD] = kappa + Vdiag.v[1][rules::kD];
  const auto Mdiag = rules::massDiagonal(mu11, I1, l1, c1);
  const Symbolic mdiag[3] = {Mdiag.phi, Mdiag.psi, Mdiag.length};
  for (int r = 0; r < 3; ++r) {
    CHECK(x.eval(exosim::expr::simplify(mdiag[r].ex())) == Approx(x.eval(mdiag[r].ex())).margin(1e-14));
    for (int k = 0; k < 5; ++k)
      CHECK(x.eval(exosim::expr::simplify(Vdiag.v[r][k].ex())) == Approx(x.eval(Vdiag.v[r][k].ex())).margin(1e-14));
  }
  // G1 with the frame K1.
  const Symbolic phi = var(Sym::Phi, 0);
  const rules::Vec3<Symbolic> g{var(Sym::GravityX), var(Sym::GravityY), var(Sym::GravityZ)};
  const auto G = rules::gravityTerms(var(Sym::Gamma, 0), l1, c1, g, rules::frame(cos(phi), sin(phi), c1, s1));
  const double f = x.of(Sym::Phi, 0);
  const rules::Vec3<double> gd{x.of(Sym::GravityX, 0), x.of(Sym::GravityY, 0), x.of(Sym::GravityZ, 0)};
  const auto Gd = rules::gravityTerms(x.of(Sym::Gamma, 0), dl1, std::cos(p1), gd,
                                      rules::frame(std::cos(f), std::sin(f), std::cos(p1), std::sin(p1)));
  CHECK(x.eval(G.phi.ex()) == Approx(Gd.phi).margin(1e-14));
  CHECK(x.eval(G.psi.ex()) == Approx(Gd.psi).margin(1e-14));
  CHECK(x.eval(G.length.ex()) == Approx(Gd.length).margin(1e-14));
}
