#include "equations.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <functional>
#include <memory>
#include <sstream>
#include <tuple>
#include <utility>

#include <exodyn/inputs.hpp>

#include "json.hpp"

namespace exosim {

namespace {

// ---- The expression tree ------------------------------------------------------------------
//
// Integers, symbols, sums, products, integer powers, cos and sin: all the element rules
// need. mul() and add() flatten, fold integer factors, merge equal factors into powers and
// drop zeros, so a rule whose factor is 0 (gravity along an axis) leaves no term; products
// keep a fixed factor order (docs/equations.md, "Reading the output").

enum class Sym {
  MuDiag, Gamma,                                       // the mass coefficients (M1, M2)
  Mass, ComRatio, Inertia, Stiffness, Damping,         // link parameters
  Gravity, GravityX, GravityY, GravityZ,
  Length, RestLength,
  LengthRate, PhiRate, PsiRate,
  PhiAcc, PsiAcc, LengthAcc,
  Phi, Psi,
  TorquePhi, TorquePsi, AxialForce, LengthForce,       // generalized forces
};

enum class Kind { Int, Symbol, Add, Mul, Pow, Cos, Sin };

struct Node;
using Ex = std::shared_ptr<const Node>;

struct Node {
  Kind kind = Kind::Int;
  long value = 0;       // Int
  Sym sym = Sym::Mass;  // Symbol
  int link = 0;         // Symbol: 0-based link (unused for g, g_x, ...)
  int exponent = 1;     // Pow
  std::vector<Ex> args;
};

Ex num(long v) {
  auto n = std::make_shared<Node>();
  n->kind = Kind::Int;
  n->value = v;
  return n;
}

Ex sym(Sym s, int link = 0) {
  auto n = std::make_shared<Node>();
  n->kind = Kind::Symbol;
  n->sym = s;
  n->link = link;
  return n;
}

Ex node(Kind k, std::vector<Ex> args, int exponent = 1) {
  auto n = std::make_shared<Node>();
  n->kind = k;
  n->args = std::move(args);
  n->exponent = exponent;
  return n;
}

bool isZero(const Ex& e) { return e->kind == Kind::Int && e->value == 0; }

bool same(const Ex& a, const Ex& b) {
  if (a->kind != b->kind) return false;
  switch (a->kind) {
    case Kind::Int: return a->value == b->value;
    case Kind::Symbol: return a->sym == b->sym && a->link == b->link;
    default:
      if (a->exponent != b->exponent || a->args.size() != b->args.size()) return false;
      for (std::size_t i = 0; i < a->args.size(); ++i)
        if (!same(a->args[i], b->args[i])) return false;
      return true;
  }
}

/// The place of a factor in a printed product: coefficient, mass coefficients, parameters,
/// g, lengths, sums, trigonometric functions of ψ, of φ, of φ_i − φ_j, rates, accelerations,
/// forces. Equal ranks keep the order the rule wrote them in.
int factorRank(const Ex& e) {
  switch (e->kind) {
    case Kind::Int: return 0;
    case Kind::Pow: return factorRank(e->args[0]);
    case Kind::Add: return 50;
    case Kind::Cos:
    case Kind::Sin: {
      const Ex& a = e->args[0];
      if (a->kind != Kind::Symbol) return 80;
      return a->sym == Sym::Psi ? 60 : 70;
    }
    case Kind::Symbol:
      switch (e->sym) {
        case Sym::MuDiag: return 10;
        case Sym::Gamma: return 11;
        case Sym::Mass: return 20;
        case Sym::ComRatio: return 21;
        case Sym::Inertia: return 22;
        case Sym::Stiffness: return 23;
        case Sym::Damping: return 24;
        case Sym::Gravity:
        case Sym::GravityX:
        case Sym::GravityY:
        case Sym::GravityZ: return 30;
        case Sym::Length: return 40;
        case Sym::RestLength: return 41;
        case Sym::Phi:
        case Sym::Psi: return 45;
        case Sym::LengthRate: return 90;
        case Sym::PhiRate: return 91;
        case Sym::PsiRate: return 92;
        case Sym::PhiAcc:
        case Sym::PsiAcc:
        case Sym::LengthAcc: return 95;
        default: return 99;
      }
    default: return 99;
  }
}

Ex mul(const std::vector<Ex>& in) {
  long coef = 1;
  std::vector<std::pair<Ex, int>> bases;
  std::function<void(const Ex&)> take = [&](const Ex& f) {
    if (f->kind == Kind::Int) {
      coef *= f->value;
    } else if (f->kind == Kind::Mul) {
      for (const Ex& a : f->args) take(a);
    } else {
      Ex base = f;
      int e = 1;
      if (f->kind == Kind::Pow) {
        base = f->args[0];
        e = f->exponent;
      }
      for (auto& b : bases)
        if (same(b.first, base)) {
          b.second += e;
          return;
        }
      bases.emplace_back(base, e);
    }
  };
  for (const Ex& f : in) take(f);
  if (coef == 0) return num(0);
  std::vector<Ex> factors;
  for (const auto& b : bases) factors.push_back(b.second == 1 ? b.first : node(Kind::Pow, {b.first}, b.second));
  std::stable_sort(factors.begin(), factors.end(),
                   [](const Ex& a, const Ex& b) { return factorRank(a) < factorRank(b); });
  if (factors.empty()) return num(coef);
  if (coef == 1 && factors.size() == 1) return factors[0];
  if (coef != 1) factors.insert(factors.begin(), num(coef));
  return node(Kind::Mul, std::move(factors));
}

Ex add(const std::vector<Ex>& in) {
  long constant = 0;
  std::vector<Ex> terms;
  std::function<void(const Ex&)> take = [&](const Ex& t) {
    if (t->kind == Kind::Int)
      constant += t->value;
    else if (t->kind == Kind::Add)
      for (const Ex& a : t->args) take(a);
    else
      terms.push_back(t);
  };
  for (const Ex& t : in) take(t);
  if (constant != 0) terms.push_back(num(constant));
  if (terms.empty()) return num(0);
  if (terms.size() == 1) return terms[0];
  return node(Kind::Add, std::move(terms));
}

Ex neg(const Ex& e) { return mul({num(-1), e}); }
Ex power(const Ex& e, int k) { return mul(std::vector<Ex>(static_cast<std::size_t>(k), e)); }
Ex cosOf(const Ex& e) { return node(Kind::Cos, {e}); }
Ex sinOf(const Ex& e) { return node(Kind::Sin, {e}); }

// ---- Printers ---------------------------------------------------------------------------------

const char* const kSubDigits[] = {"₀", "₁", "₂", "₃", "₄", "₅", "₆", "₇", "₈", "₉"};
const char* const kSupDigits[] = {"⁰", "¹", "²", "³", "⁴", "⁵", "⁶", "⁷", "⁸", "⁹"};

std::string digitsWith(int v, const char* const table[]) {
  std::string s;
  for (char ch : std::to_string(v)) s += table[ch - '0'];
  return s;
}

/// Display width of UTF-8 text: code points, less combining marks (U+0300–U+036F).
std::size_t displayWidth(const std::string& s) {
  std::size_t w = 0;
  for (std::size_t i = 0; i < s.size();) {
    const unsigned char c = static_cast<unsigned char>(s[i]);
    std::size_t len = c < 0x80 ? 1 : (c >> 5) == 6 ? 2 : (c >> 4) == 14 ? 3 : 4;
    if (len == 2 && i + 1 < s.size()) {
      const unsigned cp = ((c & 0x1Fu) << 6) | (static_cast<unsigned char>(s[i + 1]) & 0x3Fu);
      if (cp >= 0x300 && cp <= 0x36F) {
        i += len;
        continue;
      }
    }
    ++w;
    i += len;
  }
  return w;
}

class Printer {
 public:
  explicit Printer(EquationsFormat f) : f_(f) {}

  bool text() const { return f_ == EquationsFormat::Text; }
  bool sympy() const { return f_ == EquationsFormat::Sympy; }
  bool tex() const { return f_ == EquationsFormat::Latex || f_ == EquationsFormat::Markdown; }
  const char* minus() const { return text() ? "−" : "-"; }

  /// An expression, with its sign.
  std::string print(const Ex& e) const {
    if (e->kind == Kind::Add) {
      std::string s;
      bool first = true;
      for (const auto& [negative, body] : terms(e)) {
        if (first)
          s += negative ? std::string(minus()) + body : body;
        else
          s += std::string(negative ? " " : " + ") + (negative ? std::string(minus()) + " " : "") + body;
        first = false;
      }
      return s;
    }
    return isNegative(e) ? std::string(minus()) + body(e) : body(e);
  }

  /// The top-level terms of a sum (one for anything else): (negative, the term's magnitude).
  std::vector<std::pair<bool, std::string>> terms(const Ex& e) const {
    std::vector<std::pair<bool, std::string>> out;
    if (e->kind == Kind::Add)
      for (const Ex& t : e->args) out.emplace_back(isNegative(t), body(t));
    else
      out.emplace_back(isNegative(e), body(e));
    return out;
  }

  std::string symbol(Sym s, int link) const {
    const int k = link + 1;  // links are numbered from 1 in every output
    if (sympy()) {
      const std::string i = "_" + std::to_string(k);
      switch (s) {
        case Sym::MuDiag: return "mu" + i + i;
        case Sym::Gamma: return "gamma" + i;
        case Sym::Mass: return "m" + i;
        case Sym::ComRatio: return "n" + i;
        case Sym::Inertia: return "I" + i;
        case Sym::Stiffness: return "k" + i;
        case Sym::Damping: return "c" + i;
        case Sym::Gravity: return "g";
        case Sym::GravityX: return "g_x";
        case Sym::GravityY: return "g_y";
        case Sym::GravityZ: return "g_z";
        case Sym::Length: return "l" + i;
        case Sym::RestLength: return "l0" + i;
        case Sym::LengthRate: return "ld" + i;
        case Sym::PhiRate: return "phid" + i;
        case Sym::PsiRate: return "psid" + i;
        case Sym::PhiAcc: return "phidd" + i;
        case Sym::PsiAcc: return "psidd" + i;
        case Sym::LengthAcc: return "ldd" + i;
        case Sym::Phi: return "phi" + i;
        case Sym::Psi: return "psi" + i;
        case Sym::TorquePhi: return "M_phi" + i;
        case Sym::TorquePsi: return "M_psi" + i;
        case Sym::AxialForce: return "Fa" + i;
        case Sym::LengthForce: return "F" + i;
      }
    }
    if (text()) {
      const std::string i = digitsWith(k, kSubDigits);
      switch (s) {
        case Sym::MuDiag: return "μ" + i + (k >= 10 ? "," : "") + i;
        case Sym::Gamma: return "γ" + i;
        case Sym::Mass: return "m" + i;
        case Sym::ComRatio: return "n" + i;
        case Sym::Inertia: return "I" + i;
        case Sym::Stiffness: return "k" + i;
        case Sym::Damping: return "c" + i;
        case Sym::Gravity: return "g";
        case Sym::GravityX: return "g_x";
        case Sym::GravityY: return "g_y";
        case Sym::GravityZ: return "g_z";
        case Sym::Length: return "l" + i;
        case Sym::RestLength: return "l0" + i;
        case Sym::LengthRate: return "l̇" + i;
        case Sym::PhiRate: return "φ̇" + i;
        case Sym::PsiRate: return "ψ̇" + i;
        case Sym::PhiAcc: return "φ̈" + i;
        case Sym::PsiAcc: return "ψ̈" + i;
        case Sym::LengthAcc: return "l̈" + i;
        case Sym::Phi: return "φ" + i;
        case Sym::Psi: return "ψ" + i;
        case Sym::TorquePhi: return "Mφ" + i;
        case Sym::TorquePsi: return "Mψ" + i;
        case Sym::AxialForce: return "Fa" + i;
        case Sym::LengthForce: return "F" + i;
      }
    }
    const std::string i = "_{" + std::to_string(k) + "}";
    switch (s) {
      case Sym::MuDiag:
        return "\\mu_{" + std::to_string(k) + (k >= 10 ? "," : "") + std::to_string(k) + "}";
      case Sym::Gamma: return "\\gamma" + i;
      case Sym::Mass: return "m" + i;
      case Sym::ComRatio: return "n" + i;
      case Sym::Inertia: return "I" + i;
      case Sym::Stiffness: return "k" + i;
      case Sym::Damping: return "c" + i;
      case Sym::Gravity: return "g";
      case Sym::GravityX: return "g_{x}";
      case Sym::GravityY: return "g_{y}";
      case Sym::GravityZ: return "g_{z}";
      case Sym::Length: return "l" + i;
      case Sym::RestLength: return "l_{0," + std::to_string(k) + "}";
      case Sym::LengthRate: return "\\dot{l}" + i;
      case Sym::PhiRate: return "\\dot{\\varphi}" + i;
      case Sym::PsiRate: return "\\dot{\\psi}" + i;
      case Sym::PhiAcc: return "\\ddot{\\varphi}" + i;
      case Sym::PsiAcc: return "\\ddot{\\psi}" + i;
      case Sym::LengthAcc: return "\\ddot{l}" + i;
      case Sym::Phi: return "\\varphi" + i;
      case Sym::Psi: return "\\psi" + i;
      case Sym::TorquePhi: return "M_{\\varphi " + std::to_string(k) + "}";
      case Sym::TorquePsi: return "M_{\\psi " + std::to_string(k) + "}";
      case Sym::AxialForce: return "F^{a}" + i;
      case Sym::LengthForce: return "F" + i;
    }
    return "?";
  }

  std::string paren(const std::string& s) const {
    return tex() ? "\\left(" + s + "\\right)" : "(" + s + ")";
  }

 private:
  static bool isNegative(const Ex& e) {
    if (e->kind == Kind::Int) return e->value < 0;
    return e->kind == Kind::Mul && e->args[0]->kind == Kind::Int && e->args[0]->value < 0;
  }

  std::string sup(int k) const {
    if (text()) return digitsWith(k, kSupDigits);
    if (sympy()) return "**" + std::to_string(k);
    return "^{" + std::to_string(k) + "}";
  }

  /// The magnitude of e (its sign is printed by the caller).
  std::string body(const Ex& e) const {
    switch (e->kind) {
      case Kind::Int: return std::to_string(std::labs(e->value));
      case Kind::Symbol: return symbol(e->sym, e->link);
      case Kind::Add: return print(e);
      case Kind::Mul: {
        std::vector<std::string> parts;
        for (const Ex& f : e->args) {
          if (f->kind == Kind::Int) {
            if (std::labs(f->value) != 1) parts.push_back(std::to_string(std::labs(f->value)));
          } else {
            parts.push_back(factor(f));
          }
        }
        std::string s;
        for (std::size_t i = 0; i < parts.size(); ++i) {
          if (i > 0) s += sympy() ? "*" : " ";
          s += parts[i];
        }
        return s;
      }
      case Kind::Pow: {
        const Ex& b = e->args[0];
        if (b->kind == Kind::Cos || b->kind == Kind::Sin) return trig(b, e->exponent);
        if (b->kind == Kind::Symbol) return body(b) + sup(e->exponent);
        return paren(print(b)) + sup(e->exponent);
      }
      case Kind::Cos:
      case Kind::Sin: return trig(e, 1);
    }
    return "?";
  }

  std::string factor(const Ex& f) const { return f->kind == Kind::Add ? paren(print(f)) : body(f); }

  std::string trig(const Ex& e, int exponent) const {
    const bool c = e->kind == Kind::Cos;
    const Ex& a = e->args[0];
    if (sympy()) {
      std::string s = std::string(c ? "sp.cos(" : "sp.sin(") + print(a) + ")";
      return exponent > 1 ? s + sup(exponent) : s;
    }
    std::string name = tex() ? (c ? "\\cos" : "\\sin") : (c ? "cos" : "sin");
    if (exponent > 1) name += sup(exponent);
    if (a->kind == Kind::Symbol) return name + (tex() || exponent > 1 ? "" : " ") + body(a);
    return name + "(" + print(a) + ")";
  }

  EquationsFormat f_;
};

// ---- The equations ----------------------------------------------------------------------------

enum Coord { kPhi = 0, kPsi = 1, kLen = 2 };

/// The velocity matrices of docs/model.md §4.3, in the order of the matrix form.
enum Rate { kD = 0, kE, kG, kH, kF };
const char* const kRateLetter[] = {"D", "E", "G", "H", "F"};

struct Element {
  Ex value;
  std::string rule;
};

using Grid = std::vector<std::vector<Element>>;  // [row link][column link]

struct Equations {
  int n = 0;
  Grid mass[3][3];   // [row coordinate][column coordinate]: the blocks of M
  Grid vel[5][3];    // [Rate][row coordinate]
  std::vector<Element> gravity[3], spring, damper;
  std::vector<Element> mu_diag, gamma;  // the definitions of μ_ii and γ_i
  std::vector<Ex> lhs[3], rhs[3];       // the equations written out, per row
};

class Builder {
 public:
  explicit Builder(const EquationsSystem& s) : s_(s), n_(s.nlinks()) {}

  Equations build() const {
    Equations eq;
    eq.n = n_;
    // M1, M2: the mass coefficients in closed form.
    for (int i = 0; i < n_; ++i) {
      std::vector<Ex> distal;
      for (int k = 0; k < n_; ++k)
        if (isAncestor(i, k)) distal.push_back(sym(Sym::Mass, k));
      std::vector<Ex> mu = {mul({sym(Sym::Mass, i), power(sym(Sym::ComRatio, i), 2)})};
      std::vector<Ex> gm = {mul({sym(Sym::Mass, i), sym(Sym::ComRatio, i)})};
      mu.insert(mu.end(), distal.begin(), distal.end());
      gm.insert(gm.end(), distal.begin(), distal.end());
      eq.mu_diag.push_back({add(mu), "M1"});
      eq.gamma.push_back({add(gm), "M2"});
    }
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 3; ++c) eq.mass[r][c] = grid([&](int i, int j) { return massElement(r, i, c, j); });
      for (int v = 0; v < 5; ++v)
        eq.vel[v][r] = grid([&](int i, int j) { return velocityElement(r, i, v, j); });
    }
    for (int i = 0; i < n_; ++i) {
      for (int r = 0; r < 3; ++r) eq.gravity[r].push_back(gravityElement(r, i));
      const bool free_length = !s_.prescribed[i];
      // S1, S2: only on elastic links (a prescribed length has no spring or damper in the system).
      eq.spring.push_back(
          {s_.spring[i] && free_length
               ? mul({sym(Sym::Stiffness, i), add({sym(Sym::Length, i), neg(sym(Sym::RestLength, i))})})
               : num(0),
           "S1"});
      eq.damper.push_back(
          {s_.damper[i] && free_length ? mul({sym(Sym::Damping, i), sym(Sym::LengthRate, i)}) : num(0), "S2"});
    }
    // The equations written out: M q̈ (own block first, as (13)–(15) order them), then the
    // velocity terms in the order of the seed's (8)–(10), then gravity, spring, damper.
    static const Coord acc_order[3][3] = {{kPhi, kPsi, kLen}, {kPsi, kPhi, kLen}, {kLen, kPhi, kPsi}};
    static const Rate rate_order[5] = {kD, kE, kH, kF, kG};
    static const Sym acc_sym[3] = {Sym::PhiAcc, Sym::PsiAcc, Sym::LengthAcc};
    for (int r = 0; r < 3; ++r)
      for (int i = 0; i < n_; ++i) {
        std::vector<Ex> t;
        for (Coord c : acc_order[r])
          for (int j = 0; j < n_; ++j) t.push_back(mul({eq.mass[r][c][i][j].value, sym(acc_sym[c], j)}));
        for (Rate v : rate_order)
          for (int j = 0; j < n_; ++j) t.push_back(mul({eq.vel[v][r][i][j].value, rateProduct(v, j)}));
        t.push_back(eq.gravity[r][i].value);
        if (r == kLen) {
          t.push_back(eq.spring[i].value);
          t.push_back(eq.damper[i].value);
        }
        eq.lhs[r].push_back(add(t));
        eq.rhs[r].push_back(sym(r == kPhi   ? Sym::TorquePhi
                                : r == kPsi ? Sym::TorquePsi
                                : s_.prescribed[i] ? Sym::LengthForce
                                                   : Sym::AxialForce,
                                i));
      }
    return eq;
  }

  /// The rate product that multiplies velocity matrix v in column j, with its factor 2.
  static Ex rateProduct(int v, int j) {
    const Ex fd = sym(Sym::PhiRate, j), pd = sym(Sym::PsiRate, j), ld = sym(Sym::LengthRate, j);
    switch (v) {
      case kD: return power(fd, 2);
      case kE: return power(pd, 2);
      case kG: return mul({num(2), fd, pd});
      case kH: return mul({num(2), ld, fd});
      default: return mul({num(2), ld, pd});
    }
  }

  bool isAncestor(int a, int j) const {
    for (int p = s_.parents[j]; p >= 0; p = s_.parents[p])
      if (p == a) return true;
    return false;
  }

 private:
  template <typename F>
  Grid grid(F f) const {
    Grid g(static_cast<std::size_t>(n_), std::vector<Element>(static_cast<std::size_t>(n_)));
    for (int i = 0; i < n_; ++i)
      for (int j = 0; j < n_; ++j) g[i][j] = f(i, j);
    return g;
  }

  /// μ_ij (M1, M2): μ_ii, γ of the deeper link for an ancestor pair, none across branches.
  Ex mu(int i, int j) const {
    if (i == j) return sym(Sym::MuDiag, i);
    if (isAncestor(i, j)) return sym(Sym::Gamma, j);
    if (isAncestor(j, i)) return sym(Sym::Gamma, i);
    return nullptr;
  }

  static Ex cpsi(int i) { return cosOf(sym(Sym::Psi, i)); }
  static Ex spsi(int i) { return sinOf(sym(Sym::Psi, i)); }
  static Ex len(int i) { return sym(Sym::Length, i); }
  static Ex delta(int i, int j) { return add({sym(Sym::Phi, i), neg(sym(Sym::Phi, j))}); }
  /// I_i + μ_ii l_i², the link's moment of inertia about its proximal joint.
  static Ex jointInertia(int i) {
    return add({sym(Sym::Inertia, i), mul({sym(Sym::MuDiag, i), power(len(i), 2)})});
  }

  /// M(r_i, c_j): docs/model.md §2, M3 on the diagonal block, M4–M9 for an ancestor pair.
  Element massElement(int r, int i, int c, int j) const {
    if (i == j) {
      if (r != c) return {num(0), "M3"};
      if (r == kPhi) return {mul({jointInertia(i), power(cpsi(i), 2)}), "M3"};
      if (r == kPsi) return {jointInertia(i), "M3"};
      return {sym(Sym::MuDiag, i), "M3"};
    }
    const Ex m = mu(i, j);
    if (!m) return {num(0), ""};
    const Ex ci = cpsi(i), si = spsi(i), cj = cpsi(j), sj = spsi(j), li = len(i), lj = len(j);
    const Ex cd = cosOf(delta(i, j)), sd = sinOf(delta(i, j));
    switch (r * 3 + c) {
      case kPhi * 3 + kPhi: return {mul({m, li, lj, ci, cj, cd}), "M4"};
      case kPhi * 3 + kPsi: return {mul({m, li, lj, ci, sj, sd}), "M5"};
      case kPhi * 3 + kLen: return {neg(mul({m, li, ci, cj, sd})), "M6"};
      case kPsi * 3 + kPhi: return {neg(mul({m, li, lj, si, cj, sd})), "M5'"};
      case kPsi * 3 + kPsi: return {mul({m, li, lj, add({mul({si, sj, cd}), mul({ci, cj})})}), "M7"};
      case kPsi * 3 + kLen: return {mul({m, li, add({mul({ci, sj}), neg(mul({si, cj, cd}))})}), "M8"};
      case kLen * 3 + kPhi: return {mul({m, lj, ci, cj, sd}), "M6'"};
      case kLen * 3 + kPsi: return {mul({m, lj, add({mul({si, cj}), neg(mul({ci, sj, cd}))})}), "M8'"};
      default: return {mul({m, add({mul({ci, cj, cd}), mul({si, sj})})}), "M9"};
    }
  }

  /// Velocity matrix v, row r_i, column j: docs/model.md §4.3, V1–V15 with the rotary terms
  /// C2 on the diagonal. For j = i the rules are written at Δ = 0 (cos Δ = 1, sin Δ = 0,
  /// cos² + sin² = 1), so that the terms that vanish there are not printed.
  Element velocityElement(int r, int i, int v, int j) const {
    static const char* const rules[3][5] = {
        {"V1", "V2", "V3", "V4", "V5"}, {"V6", "V7", "V8", "V9", "V10"}, {"V11", "V12", "V13", "V14", "V15"}};
    const std::string rule = rules[r][v];
    const Ex ci = cpsi(i), si = spsi(i), li = len(i);
    if (i == j) {
      const Ex m = sym(Sym::MuDiag, i);
      switch (r * 5 + v) {
        case kPhi * 5 + kG: return {neg(mul({jointInertia(i), ci, si})), "V3, C2"};
        case kPhi * 5 + kH: return {mul({m, li, power(ci, 2)}), rule};
        case kPsi * 5 + kD: return {mul({jointInertia(i), ci, si}), "V6, C2"};
        case kPsi * 5 + kF: return {mul({m, li}), rule};
        case kLen * 5 + kD: return {neg(mul({m, li, power(ci, 2)})), rule};
        case kLen * 5 + kE: return {neg(mul({m, li})), rule};
        default: return {num(0), rule};
      }
    }
    const Ex m = mu(i, j);
    if (!m) return {num(0), ""};
    const Ex cj = cpsi(j), sj = spsi(j), lj = len(j);
    const Ex cd = cosOf(delta(i, j)), sd = sinOf(delta(i, j));
    switch (r * 5 + v) {
      case kPhi * 5 + kD: return {mul({m, li, lj, ci, cj, sd}), rule};
      case kPhi * 5 + kE: return {mul({m, li, lj, ci, cj, sd}), rule};
      case kPhi * 5 + kG: return {neg(mul({m, li, lj, ci, sj, cd})), rule};
      case kPhi * 5 + kH: return {mul({m, li, ci, cj, cd}), rule};
      case kPhi * 5 + kF: return {mul({m, li, ci, sj, sd}), rule};
      case kPsi * 5 + kD: return {mul({m, li, lj, si, cj, cd}), rule};
      case kPsi * 5 + kE: return {mul({m, li, lj, add({mul({si, cj, cd}), neg(mul({ci, sj}))})}), rule};
      case kPsi * 5 + kG: return {mul({m, li, lj, si, sj, sd}), rule};
      case kPsi * 5 + kH: return {neg(mul({m, li, si, cj, sd})), rule};
      case kPsi * 5 + kF: return {mul({m, li, add({mul({si, sj, cd}), mul({ci, cj})})}), rule};
      case kLen * 5 + kD: return {neg(mul({m, lj, ci, cj, cd})), rule};
      case kLen * 5 + kE: return {neg(mul({m, lj, add({mul({ci, cj, cd}), mul({si, sj})})})), rule};
      case kLen * 5 + kG: return {neg(mul({m, lj, ci, sj, sd})), rule};
      case kLen * 5 + kH: return {mul({m, ci, cj, sd}), rule};
      default: return {mul({m, add({mul({si, cj}), neg(mul({ci, sj, cd}))})}), rule};
    }
  }

  /// G1 (docs/model.md §6): −γ_i l_i cos ψ_i (g·e_φ), −γ_i l_i (g·e_ψ), −γ_i (g·u).
  Element gravityElement(int r, int i) const {
    Ex g[3] = {num(0), num(0), num(0)};
    if (s_.gravity.kind == SymbolicGravity::Kind::Axis) {
      g[s_.gravity.axis] = s_.gravity.sign > 0 ? sym(Sym::Gravity) : neg(sym(Sym::Gravity));
    } else if (s_.gravity.kind == SymbolicGravity::Kind::Vector) {
      g[0] = sym(Sym::GravityX);
      g[1] = sym(Sym::GravityY);
      g[2] = sym(Sym::GravityZ);
    }
    const Ex cf = cosOf(sym(Sym::Phi, i)), sf = sinOf(sym(Sym::Phi, i)), cp = cpsi(i), sp = spsi(i);
    const Ex gm = sym(Sym::Gamma, i);
    if (r == kPhi) {
      const Ex dot = add({neg(mul({g[0], sf})), mul({g[1], cf})});
      return {neg(mul({gm, len(i), cp, dot})), "G1"};
    }
    if (r == kPsi) {
      const Ex dot = add({neg(mul({g[0], sp, cf})), neg(mul({g[1], sp, sf})), mul({g[2], cp})});
      return {neg(mul({gm, len(i), dot})), "G1"};
    }
    const Ex dot = add({mul({g[0], cp, cf}), mul({g[1], cp, sf}), mul({g[2], sp})});
    return {neg(mul({gm, dot})), "G1"};
  }

  const EquationsSystem& s_;
  int n_;
};

// ---- Writers -----------------------------------------------------------------------------------

const char* const kCoordText[3] = {"φ", "ψ", "l"};
const char* const kCoordTex[3] = {"\\varphi", "\\psi", "l"};
const char* const kCoordPy[3] = {"phi", "psi", "l"};
/// The paper's letter of mass block (row r, column c): A own coordinate, then B, C.
char massLetter(int r, int c) {
  static const char letters[3][3] = {{'A', 'B', 'C'}, {'B', 'A', 'C'}, {'B', 'C', 'A'}};
  return letters[r][c];
}
const char* const kEquationNumber[3] = {"13", "14", "15"};

std::string texEscape(const std::string& s) {
  std::string o;
  for (char ch : s) {
    switch (ch) {
      case '\\': o += "\\textbackslash{}"; break;
      case '{': case '}': case '$': case '&': case '#': case '%': case '_':
        o += '\\';
        o += ch;
        break;
      case '^': o += "\\^{}"; break;
      case '-': o += "-{}"; break;  // no ligature: "--links" stays two hyphens
      case '~': o += "\\~{}"; break;
      default: o += (static_cast<unsigned char>(ch) < 0x20) ? ' ' : ch;
    }
  }
  return o;
}

std::string markdownEscape(const std::string& s) {
  std::string o;
  for (char ch : s) {
    if (std::string("\\`*_[]<>|$").find(ch) != std::string::npos) o += '\\';
    o += (static_cast<unsigned char>(ch) < 0x20) ? ' ' : ch;
  }
  return o;
}

/// One line, no control characters (a name in a text line or a Python comment).
std::string oneLine(const std::string& s) {
  std::string o;
  for (char ch : s) o += (static_cast<unsigned char>(ch) < 0x20 || ch == 0x7f) ? ' ' : ch;
  return o;
}

std::string number(double v) { return shortestDecimal(v); }

/// The shared description of the system, in words for each writer.
struct Describe {
  const EquationsSystem& s;

  std::string title() const {
    const int n = s.nlinks();
    bool chain = true;
    for (int i = 0; i < n; ++i) chain = chain && s.parents[i] == i - 1;
    std::string kind = n == 1 ? "a single link" : "a " + std::to_string(n) + "-link " + (chain ? "chain" : "tree");
    return kind + " (" + s.origin + ")";
  }

  /// g in one of the formats.
  std::string gravity(const Printer& p) const {
    const auto& g = s.gravity;
    if (g.kind == SymbolicGravity::Kind::None) return "";
    if (g.kind == SymbolicGravity::Kind::Vector)
      return "(" + p.symbol(Sym::GravityX, 0) + ", " + p.symbol(Sym::GravityY, 0) + ", " + p.symbol(Sym::GravityZ, 0) + ")";
    std::string c[3] = {"0", "0", "0"};
    c[g.axis] = (g.sign < 0 ? std::string(p.minus()) : "") + "g";
    return "(" + c[0] + ", " + c[1] + ", " + c[2] + ")";
  }

  std::string gravityWords() const {
    const auto& g = s.gravity;
    std::string w;
    if (g.kind == SymbolicGravity::Kind::None) return "none (no gravity terms)";
    if (g.kind == SymbolicGravity::Kind::Axis) {
      w = std::string("along ") + (g.sign < 0 ? "-" : "+") + "xyz"[g.axis];
      if (s.has_gravity_value) w += ", g = " + number(s.gravity_value.norm()) + " m/s^2 in the config";
    } else {
      w = "a general direction";
      if (s.has_gravity_value)
        w += ", (" + number(s.gravity_value[0]) + ", " + number(s.gravity_value[1]) + ", " +
             number(s.gravity_value[2]) + ") m/s^2 in the config";
    }
    return w;
  }

  std::string parent(int i) const {
    const int p = s.parents[i];
    if (p < 0) return "base";
    return std::to_string(p + 1);
  }

  std::string name(int i) const {
    return s.names.empty() ? std::string() : s.names[static_cast<std::size_t>(i)];
  }

  /// "spring k_1, damper c_1" / "prescribed length ..." in one of the formats.
  std::string terms(const Printer& p, int i, bool with_math_delims) const {
    auto m = [&](const std::string& x) { return with_math_delims ? "$" + x + "$" : x; };
    if (s.prescribed[i]) {
      const std::string dl = p.text() ? "Δl" + digitsWith(i + 1, kSubDigits) : "\\Delta l_{" + std::to_string(i + 1) + "}";
      return "prescribed length " +
             m(p.symbol(Sym::Length, i) + " = " + p.symbol(Sym::RestLength, i) + " + " + dl + "(t)") +
             " imposed, no spring or damper; " + m(p.symbol(Sym::LengthForce, i)) +
             " is the axial force that imposes it";
    }
    std::vector<std::string> parts;
    if (s.spring[i]) parts.push_back("spring " + m(p.symbol(Sym::Stiffness, i)));
    if (s.damper[i]) parts.push_back("damper " + m(p.symbol(Sym::Damping, i)));
    if (parts.empty()) return "no spring, no damper";
    std::string o = parts[0];
    if (parts.size() > 1) o += ", " + parts[1];
    return o;
  }
};

/// Element names: "A_φ[1,2]" (text), "(A_{\varphi})_{1,2}" (TeX).
std::string elementName(const Printer& p, const std::string& letter, int r, int i, int j) {
  if (p.text()) return letter + "_" + kCoordText[r] + "[" + std::to_string(i + 1) + (j >= 0 ? "," + std::to_string(j + 1) : "") + "]";
  return "(" + letter + "_{" + kCoordTex[r] + "})_{" + std::to_string(i + 1) +
         (j >= 0 ? "," + std::to_string(j + 1) : "") + "}";
}

struct Block {
  std::string letter;
  int row;
  const Grid* grid = nullptr;                 // a matrix
  const std::vector<Element>* vec = nullptr;  // or a vector
};

/// The blocks of equation (13 + r), in the order of the matrix form.
std::vector<Block> blocksOf(const Equations& eq, int r) {
  std::vector<Block> b;
  static const int cols[3][3] = {{kPhi, kPsi, kLen}, {kPsi, kPhi, kLen}, {kLen, kPhi, kPsi}};
  for (int c : cols[r]) b.push_back({std::string(1, massLetter(r, c)), r, &eq.mass[r][c], nullptr});
  for (int v = 0; v < 5; ++v) b.push_back({kRateLetter[v], r, &eq.vel[v][r], nullptr});
  b.push_back({"K", r, nullptr, &eq.gravity[r]});
  if (r == kLen) {
    b.push_back({"S", r, nullptr, &eq.spring});
    b.push_back({"R", r, nullptr, &eq.damper});
  }
  return b;
}

/// The nonzero elements of a block: (i, j or −1, element).
std::vector<std::tuple<int, int, const Element*>> nonzero(const Block& b) {
  std::vector<std::tuple<int, int, const Element*>> out;
  if (b.grid) {
    for (std::size_t i = 0; i < b.grid->size(); ++i)
      for (std::size_t j = 0; j < (*b.grid)[i].size(); ++j)
        if (!isZero((*b.grid)[i][j].value)) out.emplace_back(int(i), int(j), &(*b.grid)[i][j]);
  } else {
    for (std::size_t i = 0; i < b.vec->size(); ++i)
      if (!isZero((*b.vec)[i].value)) out.emplace_back(int(i), -1, &(*b.vec)[i]);
  }
  return out;
}

/// Joins terms into lines of at most `width` (display columns, text) or `width` source
/// characters (TeX), each line after the first starting with its sign.
std::vector<std::string> wrapTerms(const Printer& p, const Ex& sum, const std::string& tail,
                                   std::size_t width) {
  std::vector<std::string> lines;
  std::string line;
  bool first = true;
  auto pieces = p.terms(sum);
  pieces.emplace_back(false, tail);
  for (std::size_t k = 0; k < pieces.size(); ++k) {
    const auto& [negative, body] = pieces[k];
    std::string piece;
    if (k + 1 == pieces.size())
      piece = body;
    else if (first)
      piece = negative ? std::string(p.minus()) + body : body;
    else
      piece = std::string(negative ? p.minus() : "+") + " " + body;
    if (!line.empty() && (p.text() ? displayWidth(line + " " + piece) : line.size() + 1 + piece.size()) > width) {
      lines.push_back(line);
      line.clear();
    }
    if (!line.empty()) line += " ";
    line += piece;
    first = false;
  }
  lines.push_back(line);
  return lines;
}

// ---- text -----------------------------------------------------------------------------

std::string writeText(const EquationsSystem& s, const Equations& eq) {
  const Printer p(EquationsFormat::Text);
  const Describe d{s};
  const int n = eq.n;
  std::ostringstream o;
  o << "Equations of motion of " << d.title() << "\n"
    << "M(q) q̈ + h(q, q̇) = Q in the paper's matrix form (13)–(15), every element by the rules of\n"
    << "docs/model.md (cited on the right); this output is described in docs/equations.md.\n\n";
  o << "Links (numbered from 1):\n";
  for (int i = 0; i < n; ++i) {
    o << "  " << i + 1;
    if (!d.name(i).empty()) o << " '" << oneLine(d.name(i)) << "'";
    o << ": parent " << d.parent(i) << "; " << d.terms(p, i, false) << "\n";
  }
  o << "Gravity: ";
  if (s.gravity.kind == SymbolicGravity::Kind::None)
    o << d.gravityWords() << "\n";
  else
    o << "g = " << d.gravity(p) << ", " << d.gravityWords() << "\n";
  o << "Symbols: φᵢ azimuth, ψᵢ elevation [rad]; lᵢ length, l0ᵢ rest length [m]; a dot is d/dt.\n"
    << "  mᵢ mass [kg], nᵢ COM ratio (the COM at nᵢ lᵢ from the proximal joint), Iᵢ transverse\n"
    << "  moment of inertia about the COM [kg m²], kᵢ axial stiffness [N/m], cᵢ axial damping\n"
    << "  [N s/m]; Mφᵢ, Mψᵢ generalized torques [N m], Faᵢ axial force [N].\n\n";

  o << "Mass coefficients (docs/model.md §2):\n";
  for (int i = 0; i < n; ++i)
    o << "  " << p.symbol(Sym::MuDiag, i) << " = " << p.print(eq.mu_diag[i].value) << "   (M1)\n";
  for (int i = 0; i < n; ++i)
    o << "  " << p.symbol(Sym::Gamma, i) << " = " << p.print(eq.gamma[i].value) << "   (M2)\n";
  o << "  μᵢⱼ = γⱼ when link i is an ancestor of link j (μⱼᵢ = μᵢⱼ), 0 for links on different\n"
    << "  branches (M2); γᵢ is also the gravity coefficient (G1).\n\n";

  o << "Matrix form (docs/model.md §4.3: D, E, G, H, F multiply φ̇², ψ̇², (φ̇ψ̇), (l̇φ̇), (l̇ψ̇) in\n"
    << "every equation):\n"
    << "  A_φ φ̈ + B_φ ψ̈ + C_φ l̈ + D_φ φ̇² + E_φ ψ̇² + 2 G_φ (φ̇ψ̇) + 2 H_φ (l̇φ̇) + 2 F_φ (l̇ψ̇) + K_φ = M_φ   (13)\n"
    << "  A_ψ ψ̈ + B_ψ φ̈ + C_ψ l̈ + D_ψ φ̇² + E_ψ ψ̇² + 2 G_ψ (φ̇ψ̇) + 2 H_ψ (l̇φ̇) + 2 F_ψ (l̇ψ̇) + K_ψ = M_ψ   (14)\n"
    << "  A_l l̈ + B_l φ̈ + C_l ψ̈ + D_l φ̇² + E_l ψ̇² + 2 G_l (φ̇ψ̇) + 2 H_l (l̇φ̇) + 2 F_l (l̇ψ̇) + K_l + S_l + R_l = F_a   (15)\n"
    << "  with φ = (φ₁, …, φₙ)ᵀ, φ̇² = (φ̇₁², …, φ̇ₙ²)ᵀ, (φ̇ψ̇) = (φ̇₁ ψ̇₁, …, φ̇ₙ ψ̇ₙ)ᵀ, …; X[i,j] is\n"
    << "  row i (a coordinate of link i), column j (link j). K: gravity, S: springs, R: dampers;\n"
    << "  M_φ = (Mφ₁, …)ᵀ, M_ψ = (Mψ₁, …)ᵀ, F_a = (Fa₁, …)ᵀ (Fᵢ for a prescribed length).\n"
    << "  M = [A_φ B_φ C_φ; B_ψ A_ψ C_ψ; B_l C_l A_l] is symmetric: A_φ, A_ψ, A_l are, and\n"
    << "  B_ψ = B_φᵀ, B_l = C_φᵀ, C_l = C_ψᵀ.\n";

  for (int r = 0; r < 3; ++r) {
    o << "\nElements of (" << kEquationNumber[r] << "), the " << kCoordText[r] << " rows (all others are 0):\n";
    for (const Block& b : blocksOf(eq, r)) {
      const auto elems = nonzero(b);
      if (elems.empty()) {
        o << "  " << b.letter << "_" << kCoordText[r] << " = 0\n";
        continue;
      }
      for (const auto& [i, j, e] : elems)
        o << "  " << elementName(p, b.letter, r, i, j) << " = " << p.print(e->value) << "   (" << e->rule << ")\n";
    }
  }

  o << "\nThe equations written out (the products of (13)–(15) multiplied out):\n";
  static const Sym coordSym[3] = {Sym::Phi, Sym::Psi, Sym::Length};
  for (int r = 0; r < 3; ++r)
    for (int i = 0; i < n; ++i) {
      const std::string label = "  (" + p.symbol(coordSym[r], i) + ")  ";
      const std::string indent(displayWidth(label), ' ');
      const auto lines = wrapTerms(p, eq.lhs[r][i], "= " + p.print(eq.rhs[r][i]), 100);
      for (std::size_t k = 0; k < lines.size(); ++k) o << (k == 0 ? label : indent + "  ") << lines[k] << "\n";
    }
  return o.str();
}

// ---- LaTeX and Markdown -------------------------------------------------------------------

/// The matrix form, as TeX lines (without environment).
const char* const kTexMatrixForm[3][2] = {
    {"A_{\\varphi}\\ddot{\\varphi} + B_{\\varphi}\\ddot{\\psi} + C_{\\varphi}\\ddot{l} + D_{\\varphi}\\dot{\\varphi}^{2} + "
     "E_{\\varphi}\\dot{\\psi}^{2}",
     "2G_{\\varphi}(\\dot{\\varphi}\\dot{\\psi}) + 2H_{\\varphi}(\\dot{l}\\dot{\\varphi}) + "
     "2F_{\\varphi}(\\dot{l}\\dot{\\psi}) + K_{\\varphi} = M_{\\varphi}"},
    {"A_{\\psi}\\ddot{\\psi} + B_{\\psi}\\ddot{\\varphi} + C_{\\psi}\\ddot{l} + D_{\\psi}\\dot{\\varphi}^{2} + "
     "E_{\\psi}\\dot{\\psi}^{2}",
     "2G_{\\psi}(\\dot{\\varphi}\\dot{\\psi}) + 2H_{\\psi}(\\dot{l}\\dot{\\varphi}) + "
     "2F_{\\psi}(\\dot{l}\\dot{\\psi}) + K_{\\psi} = M_{\\psi}"},
    {"A_{l}\\ddot{l} + B_{l}\\ddot{\\varphi} + C_{l}\\ddot{\\psi} + D_{l}\\dot{\\varphi}^{2} + E_{l}\\dot{\\psi}^{2}",
     "2G_{l}(\\dot{\\varphi}\\dot{\\psi}) + 2H_{l}(\\dot{l}\\dot{\\varphi}) + 2F_{l}(\\dot{l}\\dot{\\psi}) + K_{l} + S_{l} + "
     "R_{l} = F^{a}"}};

std::string writeTex(const EquationsSystem& s, const Equations& eq, bool markdown, bool fragment) {
  const Printer p(markdown ? EquationsFormat::Markdown : EquationsFormat::Latex);
  const Describe d{s};
  const int n = eq.n;
  std::ostringstream o;
  auto esc = [&](const std::string& x) { return markdown ? markdownEscape(x) : texEscape(x); };
  auto heading = [&](int level, const std::string& t) {
    if (markdown)
      o << std::string(static_cast<std::size_t>(level), '#') << " " << t << "\n\n";
    else
      o << (level == 1 ? "\\section*{" : "\\subsection*{") << t << "}\n\n";
  };
  // Display math: "$$\begin{aligned} … \end{aligned}$$" in Markdown, align* in LaTeX.
  auto beginDisplay = [&]() { o << (markdown ? "$$\n\\begin{aligned}\n" : "\\begin{align*}\n"); };
  auto endDisplay = [&]() { o << (markdown ? "\\end{aligned}\n$$\n\n" : "\\end{align*}\n\n"); };
  auto rule = [&](const std::string& r) { return "&&\\text{(" + r + ")}"; };

  if (!markdown && !fragment)
    o << "% exosim equations: " << oneLine(s.origin) << " (docs/equations.md)\n"
      << "\\documentclass[10pt]{article}\n"
      << "\\usepackage{amsmath}\n"
      << "\\setlength{\\textwidth}{17cm}\\setlength{\\oddsidemargin}{-0.5cm}\n"
      << "\\setlength{\\textheight}{24cm}\\setlength{\\topmargin}{-1.5cm}\n"
      << "\\allowdisplaybreaks\n"
      << "\\begin{document}\n\n";
  else if (!markdown)
    o << "% exosim equations: " << oneLine(s.origin) << " (docs/equations.md); needs amsmath\n";

  std::string title = d.title();
  heading(1, "Equations of motion of " + esc(title));
  o << "$M(q)\\ddot{q} + h(q, \\dot{q}) = Q$ in the paper's matrix form (13)" << (markdown ? "–" : "--")
    << "(15), every element by the "
       "rules of docs/model.md (cited on the right).\n\n";
  heading(2, "Links");
  if (!markdown) o << "\\begin{itemize}\n";
  for (int i = 0; i < n; ++i) {
    o << (markdown ? "- " : "\\item ") << "link " << i + 1;
    if (!d.name(i).empty()) o << " " << (markdown ? "" : "``") << esc(d.name(i)) << (markdown ? "" : "''");
    o << ": parent " << d.parent(i) << "; " << d.terms(p, i, true) << "\n";
  }
  if (!markdown) o << "\\end{itemize}\n";
  o << "\nGravity: ";
  if (s.gravity.kind == SymbolicGravity::Kind::None)
    o << d.gravityWords() << ".\n\n";
  else
    o << "$\\mathbf{g} = " << d.gravity(p) << "$, " << esc(d.gravityWords()) << ".\n\n";

  heading(2, "Mass coefficients (docs/model.md, section 2)");
  beginDisplay();
  for (int i = 0; i < n; ++i)
    o << p.symbol(Sym::MuDiag, i) << " &= " << p.print(eq.mu_diag[i].value) << " " << rule("M1") << "\\\\\n";
  for (int i = 0; i < n; ++i)
    o << p.symbol(Sym::Gamma, i) << " &= " << p.print(eq.gamma[i].value) << " " << rule("M2")
      << (i + 1 < n ? "\\\\\n" : "\n");
  endDisplay();
  o << "$\\mu_{ij} = \\gamma_{j}$ when link $i$ is an ancestor of link $j$ ($\\mu_{ji} = \\mu_{ij}$), 0 for "
       "links on different branches (M2).\n\n";

  heading(2, "Matrix form");
  beginDisplay();
  for (int r = 0; r < 3; ++r)
    o << "& " << kTexMatrixForm[r][0] << "\\\\\n&\\quad {}+ " << kTexMatrixForm[r][1] << " &&\\text{("
      << kEquationNumber[r] << ")}" << (r < 2 ? "\\\\\n" : "\n");
  endDisplay();
  o << "$D, E, G, H, F$ multiply $\\dot{\\varphi}^{2}, \\dot{\\psi}^{2}, (\\dot{\\varphi}\\dot{\\psi}), "
       "(\\dot{l}\\dot{\\varphi}), (\\dot{l}\\dot{\\psi})$ in every equation (docs/model.md, section 4.3), "
       "with $\\dot{\\varphi}^{2} = (\\dot{\\varphi}_{1}^{2}, \\dots, \\dot{\\varphi}_{n}^{2})^{T}$, "
       "$(\\dot{\\varphi}\\dot{\\psi}) = (\\dot{\\varphi}_{1}\\dot{\\psi}_{1}, \\dots)^{T}$; "
       "$(X)_{i,j}$ is row $i$ (a coordinate of link $i$), column $j$ (link $j$). $K$: gravity, $S$: "
       "springs, $R$: dampers; $F^{a}_{i}$ is $F_{i}$ for a prescribed length. The mass matrix is "
       "symmetric: $B_{\\psi} = B_{\\varphi}^{T}$, $B_{l} = C_{\\varphi}^{T}$, $C_{l} = C_{\\psi}^{T}$.\n\n";

  static const char* const rowWords[3] = {"$\\varphi$", "$\\psi$", "$l$"};
  for (int r = 0; r < 3; ++r) {
    heading(2, std::string("Elements of (") + kEquationNumber[r] + "), the " + rowWords[r] +
                   " rows (all others are 0)");
    std::vector<std::string> zero;
    for (const Block& b : blocksOf(eq, r)) {
      const auto elems = nonzero(b);
      if (elems.empty()) {
        zero.push_back("$" + b.letter + "_{" + kCoordTex[r] + "}$");
        continue;
      }
      if (markdown) {  // one list item per element
        for (const auto& [i, j, e] : elems)
          o << "- $" << elementName(p, b.letter, r, i, j) << " = " << p.print(e->value) << "$ (" << e->rule << ")\n";
        continue;
      }
      beginDisplay();
      for (std::size_t k = 0; k < elems.size(); ++k) {
        const auto& [i, j, e] = elems[k];
        o << elementName(p, b.letter, r, i, j) << " &= " << p.print(e->value) << " " << rule(e->rule)
          << (k + 1 < elems.size() ? "\\\\\n" : "\n");
      }
      endDisplay();
    }
    if (markdown) o << "\n";
    if (!zero.empty()) {
      for (std::size_t k = 0; k < zero.size(); ++k) o << (k ? ", " : "") << zero[k];
      o << (zero.size() == 1 ? " is 0.\n\n" : " are 0.\n\n");
    }
  }

  heading(2, "The equations written out");
  static const Sym coordSym[3] = {Sym::Phi, Sym::Psi, Sym::Length};
  for (int r = 0; r < 3; ++r)
    for (int i = 0; i < n; ++i) {
      beginDisplay();
      const auto lines = wrapTerms(p, eq.lhs[r][i], "= " + p.print(eq.rhs[r][i]), 200);
      o << "(" << p.symbol(coordSym[r], i) << ")\\colon\\quad ";
      for (std::size_t k = 0; k < lines.size(); ++k)
        o << (k ? "\\\\\n&\\quad {}" : "& ") << lines[k];
      o << "\n";
      endDisplay();
    }
  if (!markdown && !fragment) o << "\\end{document}\n";
  return o.str();
}

// ---- SymPy ----------------------------------------------------------------------------------

std::string writeSympy(const EquationsSystem& s, const Equations& eq) {
  const Printer p(EquationsFormat::Sympy);
  const Describe d{s};
  const int n = eq.n;
  std::ostringstream o;
  o << "# exosim equations --format sympy: the equations of motion of " << oneLine(d.title()) << "\n"
    << "# M(q) qdd + coriolis + gravity + elastic + damping = Q, every element by the rules of\n"
    << "# docs/model.md (cited in the comments). A Python script for SymPy (docs/equations.md,\n"
    << "# \"The sympy format\"): exec it, then use n_links, parents, prescribed, the symbols, M, D, E,\n"
    << "# G, H, F, coriolis, gravity, elastic, damping, Q, lhs and rhs.\n"
    << "import sympy as sp\n\n"
    << "n_links = " << n << "\n"
    << "parents = [";
  for (int i = 0; i < n; ++i) o << (i ? ", " : "") << s.parents[i];
  o << "]  # 0-based, -1: the base\n"
    << "names = [";
  for (int i = 0; i < n; ++i) {
    std::string nm = d.name(i), q;
    for (char ch : nm) {
      if (ch == '\\' || ch == '\'') q += '\\';
      q += (static_cast<unsigned char>(ch) < 0x20) ? ' ' : ch;
    }
    o << (i ? ", " : "") << "'" << q << "'";
  }
  o << "]\n"
    << "prescribed = [";
  bool first = true;
  for (int i = 0; i < n; ++i)
    if (s.prescribed[i]) {
      o << (first ? "" : ", ") << i;
      first = false;
    }
  o << "]  # 0-based links whose length is imposed\n\n";

  o << "# Coordinates, rates, accelerations, parameters, generalized forces\n";
  static const Sym real[] = {Sym::Phi,       Sym::Psi,       Sym::Length,    Sym::PhiRate,    Sym::PsiRate,
                             Sym::LengthRate, Sym::PhiAcc,   Sym::PsiAcc,    Sym::LengthAcc,  Sym::Mass,
                             Sym::ComRatio,  Sym::Inertia,   Sym::RestLength, Sym::Stiffness, Sym::Damping,
                             Sym::TorquePhi, Sym::TorquePsi};
  // "a_1, a_2, = sp.symbols('a_1, a_2,', real=True)": a tuple for any n.
  auto symbols = [&](const std::vector<std::string>& names) {
    std::string list;
    for (const std::string& nm : names) list += nm + ", ";
    list.pop_back();
    o << list << " = sp.symbols('" << list << "', real=True)\n";
  };
  for (Sym x : real) {
    std::vector<std::string> names;
    for (int i = 0; i < n; ++i) names.push_back(p.symbol(x, i));
    symbols(names);
  }
  std::vector<std::string> forces;
  for (int i = 0; i < n; ++i) forces.push_back(p.symbol(s.prescribed[i] ? Sym::LengthForce : Sym::AxialForce, i));
  symbols(forces);
  switch (s.gravity.kind) {
    case SymbolicGravity::Kind::Axis: {
      o << "g = sp.Symbol('g', real=True)\n";
      std::string c[3] = {"0", "0", "0"};
      c[s.gravity.axis] = s.gravity.sign < 0 ? "-g" : "g";
      o << "gravity_vector = sp.Matrix([" << c[0] << ", " << c[1] << ", " << c[2] << "])\n";
      break;
    }
    case SymbolicGravity::Kind::Vector:
      o << "g_x = sp.Symbol('g_x', real=True)\ng_y = sp.Symbol('g_y', real=True)\n"
        << "g_z = sp.Symbol('g_z', real=True)\ngravity_vector = sp.Matrix([g_x, g_y, g_z])\n";
      break;
    case SymbolicGravity::Kind::None: o << "gravity_vector = sp.Matrix([0, 0, 0])\n"; break;
  }

  o << "\n# Mass coefficients (docs/model.md section 2): mu_i_i (M1) and gamma_i (M2), in closed form\n";
  for (int i = 0; i < n; ++i) o << p.symbol(Sym::MuDiag, i) << " = " << p.print(eq.mu_diag[i].value) << "  # M1\n";
  for (int i = 0; i < n; ++i) o << p.symbol(Sym::Gamma, i) << " = " << p.print(eq.gamma[i].value) << "  # M2\n";

  auto vec = [&](const char* name, Sym x, bool all_coords) {
    o << name << " = sp.Matrix([";
    bool f = true;
    static const Sym groups[3][3] = {{Sym::Phi, Sym::Psi, Sym::Length},
                                     {Sym::PhiRate, Sym::PsiRate, Sym::LengthRate},
                                     {Sym::PhiAcc, Sym::PsiAcc, Sym::LengthAcc}};
    const int gi = x == Sym::Phi ? 0 : x == Sym::PhiRate ? 1 : 2;
    for (int c = 0; c < (all_coords ? 3 : 1); ++c)
      for (int i = 0; i < n; ++i) {
        o << (f ? "" : ", ") << p.symbol(groups[gi][c], i);
        f = false;
      }
    o << "])\n";
  };
  o << "\n# Block order [phi_1..phi_n, psi_1..psi_n, l_1..l_n]\n";
  vec("q", Sym::Phi, true);
  vec("qd", Sym::PhiRate, true);
  vec("qdd", Sym::PhiAcc, true);
  o << "Q = sp.Matrix([";
  for (int r = 0; r < 3; ++r)
    for (int i = 0; i < n; ++i) o << (r || i ? ", " : "") << p.print(eq.rhs[r][i]);
  o << "])\n";

  const int N = 3 * n;
  o << "\n# The mass matrix M (3n x 3n): the blocks A, B, C of (13)-(15); elements not set are 0\n"
    << "M = sp.zeros(" << N << ", " << N << ")\n";
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c)
      for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j) {
          const Element& e = eq.mass[r][c][i][j];
          if (isZero(e.value)) continue;
          o << "M[" << r * n + i << ", " << c * n + j << "] = " << p.print(e.value) << "  # " << massLetter(r, c)
            << "_" << kCoordPy[r] << "[" << i + 1 << "," << j + 1 << "], " << e.rule << "\n";
        }
  o << "\n# The velocity matrices (3n x n, docs/model.md section 4.3): coriolis = D phid^2 + E psid^2\n"
    << "# + 2 G (phid psid) + 2 H (ld phid) + 2 F (ld psid), products per link\n";
  for (int v = 0; v < 5; ++v) {
    o << kRateLetter[v] << " = sp.zeros(" << N << ", " << n << ")\n";
    for (int r = 0; r < 3; ++r)
      for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j) {
          const Element& e = eq.vel[v][r][i][j];
          if (isZero(e.value)) continue;
          o << kRateLetter[v] << "[" << r * n + i << ", " << j << "] = " << p.print(e.value) << "  # "
            << kRateLetter[v] << "_" << kCoordPy[r] << "[" << i + 1 << "," << j + 1 << "], " << e.rule << "\n";
        }
  }
  auto products = [&](const char* name, Sym a, Sym b) {
    o << name << " = sp.Matrix([";
    for (int i = 0; i < n; ++i)
      o << (i ? ", " : "") << p.symbol(a, i) << (a == b ? "**2" : "*" + p.symbol(b, i));
    o << "])\n";
  };
  products("phid2", Sym::PhiRate, Sym::PhiRate);
  products("psid2", Sym::PsiRate, Sym::PsiRate);
  products("phid_psid", Sym::PhiRate, Sym::PsiRate);
  products("ld_phid", Sym::LengthRate, Sym::PhiRate);
  products("ld_psid", Sym::LengthRate, Sym::PsiRate);
  o << "coriolis = D*phid2 + E*psid2 + 2*G*phid_psid + 2*H*ld_phid + 2*F*ld_psid\n";

  auto column = [&](const char* name, const char* what, const std::vector<Element>* parts[3]) {
    o << "\n# " << what << "\n" << name << " = sp.zeros(" << N << ", 1)\n";
    for (int r = 0; r < 3; ++r) {
      if (!parts[r]) continue;
      for (int i = 0; i < n; ++i) {
        const Element& e = (*parts[r])[i];
        if (isZero(e.value)) continue;
        o << name << "[" << r * n + i << "] = " << p.print(e.value) << "  # " << e.rule << "\n";
      }
    }
  };
  const std::vector<Element>* g[3] = {&eq.gravity[0], &eq.gravity[1], &eq.gravity[2]};
  column("gravity", "Gravity K (docs/model.md section 6)", g);
  const std::vector<Element>* el[3] = {nullptr, nullptr, &eq.spring};
  column("elastic", "Axial springs S (docs/model.md section 7)", el);
  const std::vector<Element>* da[3] = {nullptr, nullptr, &eq.damper};
  column("damping", "Axial dampers R (docs/model.md section 7)", da);

  o << "\n# The equations written out, row by row in block order: lhs[k] = rhs[k]\n"
    << "lhs = [\n";
  for (int r = 0; r < 3; ++r)
    for (int i = 0; i < n; ++i) o << "    " << p.print(eq.lhs[r][i]) << ",\n";
  o << "]\nrhs = [";
  for (int r = 0; r < 3; ++r)
    for (int i = 0; i < n; ++i) o << (r || i ? ", " : "") << p.print(eq.rhs[r][i]);
  o << "]\n";
  return o.str();
}

}  // namespace

bool parseEquationsFormat(const std::string& name, EquationsFormat* format) {
  static const std::pair<const char*, EquationsFormat> names[] = {{"text", EquationsFormat::Text},
                                                                  {"latex", EquationsFormat::Latex},
                                                                  {"markdown", EquationsFormat::Markdown},
                                                                  {"sympy", EquationsFormat::Sympy}};
  for (const auto& [n, f] : names)
    if (name == n) {
      *format = f;
      return true;
    }
  return false;
}

bool parseGravityOption(const std::string& text, SymbolicGravity* gravity, std::string* error) {
  if (text == "vector") {
    gravity->kind = SymbolicGravity::Kind::Vector;
    return true;
  }
  if (text == "none") {
    gravity->kind = SymbolicGravity::Kind::None;
    return true;
  }
  std::string t = text;
  int sign = +1;
  if (!t.empty() && (t[0] == '-' || t[0] == '+')) {
    sign = t[0] == '-' ? -1 : +1;
    t = t.substr(1);
  }
  if (t.size() == 1 && (t[0] == 'x' || t[0] == 'y' || t[0] == 'z')) {
    gravity->kind = SymbolicGravity::Kind::Axis;
    gravity->axis = t[0] - 'x';
    gravity->sign = sign;
    return true;
  }
  *error = "--gravity must be an axis (-z, +z, -x, +x, -y, +y), 'vector' or 'none', found '" + text + "'";
  return false;
}

SymbolicGravity symbolicGravityOf(const Eigen::Vector3d& g) {
  SymbolicGravity s;
  int nonzero = 0, axis = 0;
  for (int k = 0; k < 3; ++k)
    if (g[k] != 0.0) {
      ++nonzero;
      axis = k;
    }
  if (nonzero == 0) {
    s.kind = SymbolicGravity::Kind::None;
  } else if (nonzero == 1) {
    s.kind = SymbolicGravity::Kind::Axis;
    s.axis = axis;
    s.sign = g[axis] < 0 ? -1 : +1;
  } else {
    s.kind = SymbolicGravity::Kind::Vector;
  }
  return s;
}

EquationsSystem chainSystem(int n) {
  EquationsSystem s;
  for (int i = 0; i < n; ++i) s.parents.push_back(i - 1);
  s.spring.assign(static_cast<std::size_t>(n), true);
  s.damper.assign(static_cast<std::size_t>(n), true);
  s.prescribed.assign(static_cast<std::size_t>(n), false);
  s.origin = "--links " + std::to_string(n);
  return s;
}

bool parseParentsOption(const std::string& text, std::vector<int>* parents, std::string* error) {
  parents->clear();
  std::size_t start = 0;
  int link = 1;
  while (true) {
    const std::size_t comma = text.find(',', start);
    const std::string item = text.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    if (item.empty() || item.find_first_not_of("0123456789") != std::string::npos || item.size() > 4) {
      *error = "--parents: item " + std::to_string(link) + " is '" + item +
               "', expected the parent of link " + std::to_string(link) +
               " as a whole number (0 = the base, k = link k), e.g. --parents 0,1,2,0,4,5";
      return false;
    }
    const int p = std::atoi(item.c_str());
    if (p >= link) {
      *error = "--parents: link " + std::to_string(link) + " has parent " + std::to_string(p) +
               ", which is not an earlier link (0 = the base" +
               (link > 1 ? ", or 1.." + std::to_string(link - 1) : std::string()) + ")";
      return false;
    }
    if (link > kEquationsMaxLinks) {
      *error = "--parents: more than " + std::to_string(kEquationsMaxLinks) + " links";
      return false;
    }
    parents->push_back(p - 1);
    if (comma == std::string::npos) break;
    start = comma + 1;
    ++link;
  }
  return true;
}

EquationsSystem systemFromConfig(const Config& config, const std::string& origin) {
  EquationsSystem s;
  const exodyn::Model& m = config.model;
  for (int i = 0; i < m.nlinks(); ++i) {
    const exodyn::Link& L = m.link(i);
    const bool prescribed = config.inputs[static_cast<std::size_t>(i)].length_mode == exodyn::LengthMode::Prescribed;
    s.parents.push_back(m.parent(i));
    s.spring.push_back(L.stiffness != 0.0 && !prescribed);
    s.damper.push_back(L.damping != 0.0 && !prescribed);
    s.prescribed.push_back(prescribed);
  }
  s.names = config.names;
  s.gravity = symbolicGravityOf(m.gravity());
  s.gravity_value = m.gravity();
  s.has_gravity_value = true;
  s.origin = origin;
  return s;
}

std::string printEquations(const EquationsSystem& system, EquationsFormat format, bool latex_fragment) {
  const Equations eq = Builder(system).build();
  switch (format) {
    case EquationsFormat::Text: return writeText(system, eq);
    case EquationsFormat::Latex: return writeTex(system, eq, false, latex_fragment);
    case EquationsFormat::Markdown: return writeTex(system, eq, true, false);
    case EquationsFormat::Sympy: return writeSympy(system, eq);
  }
  return "";
}

}  // namespace exosim
