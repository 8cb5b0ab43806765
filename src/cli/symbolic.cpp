// exosim — the expression tree and the symbolic scalar of `exosim equations` (symbolic.hpp).
#include "symbolic.hpp"

#include <algorithm>
#include <cstdlib>
#include <functional>
#include <numeric>
#include <utility>

namespace exosim {
namespace expr {

Ex num(long v) {
  auto n = std::make_shared<Node>();
  n->kind = Kind::Int;
  n->value = v;
  return n;
}

Ex sym(Sym s, int link) {
  auto n = std::make_shared<Node>();
  n->kind = Kind::Symbol;
  n->sym = s;
  n->link = link;
  return n;
}

namespace {

Ex node(Kind k, std::vector<Ex> args, int exponent = 1) {
  auto n = std::make_shared<Node>();
  n->kind = k;
  n->args = std::move(args);
  n->exponent = exponent;
  return n;
}

}  // namespace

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

// ---- simplify: the diagonal's presentation pass ------------------------------------------

namespace {

/// A term of a sum as coefficient × factors (the factors of a product, or the term itself).
struct Term {
  long coef = 1;
  std::vector<Ex> factors;
};

Term split(const Ex& t) {
  if (t->kind == Kind::Int) return {t->value, {}};
  if (t->kind != Kind::Mul) return {1, {t}};
  Term r;
  auto it = t->args.begin();
  if ((*it)->kind == Kind::Int) r.coef = (*it++)->value;
  r.factors.assign(it, t->args.end());
  return r;
}

Ex join(long coef, const std::vector<Ex>& factors) {
  std::vector<Ex> v{num(coef)};
  v.insert(v.end(), factors.begin(), factors.end());
  return mul(v);
}

/// Equal as multisets (the factors of a product built by mul() have distinct bases).
bool sameFactors(const std::vector<Ex>& a, const std::vector<Ex>& b) {
  if (a.size() != b.size()) return false;
  std::vector<bool> used(b.size(), false);
  for (const Ex& x : a) {
    bool found = false;
    for (std::size_t k = 0; k < b.size() && !found; ++k)
      if (!used[k] && same(x, b[k])) used[k] = found = true;
    if (!found) return false;
  }
  return true;
}

/// Like terms combine at the place of the first; terms whose coefficients cancel go.
std::vector<Term> combineLike(const std::vector<Term>& in) {
  std::vector<Term> out;
  for (const Term& t : in) {
    auto it = std::find_if(out.begin(), out.end(), [&](const Term& o) { return sameFactors(o.factors, t.factors); });
    if (it == out.end())
      out.push_back(t);
    else
      it->coef += t.coef;
  }
  out.erase(std::remove_if(out.begin(), out.end(), [](const Term& t) { return t.coef == 0; }), out.end());
  return out;
}

/// The index of the factor f² with f of kind `k` in `t` (−1 if none); its argument in *arg.
int squareOf(const Term& t, Kind k, std::size_t from, Ex* arg) {
  for (std::size_t i = from; i < t.factors.size(); ++i) {
    const Ex& f = t.factors[i];
    if (f->kind == Kind::Pow && f->exponent == 2 && f->args[0]->kind == k) {
      *arg = f->args[0]->args[0];
      return static_cast<int>(i);
    }
  }
  return -1;
}

std::vector<Ex> without(const std::vector<Ex>& f, int index) {
  std::vector<Ex> r = f;
  r.erase(r.begin() + index);
  return r;
}

/// k X sin²a + k X cos²a = k X, for one pair; true if it found one.
bool pythagoras(std::vector<Term>& terms) {
  for (std::size_t i = 0; i < terms.size(); ++i)
    for (std::size_t j = 0; j < terms.size(); ++j) {
      if (i == j || terms[i].coef != terms[j].coef) continue;
      Ex a, b;
      for (int si = squareOf(terms[i], Kind::Sin, 0, &a); si >= 0;
           si = squareOf(terms[i], Kind::Sin, static_cast<std::size_t>(si) + 1, &a))
        for (int cj = squareOf(terms[j], Kind::Cos, 0, &b); cj >= 0;
             cj = squareOf(terms[j], Kind::Cos, static_cast<std::size_t>(cj) + 1, &b)) {
          const std::vector<Ex> rest = without(terms[i].factors, si);
          if (!same(a, b) || !sameFactors(rest, without(terms[j].factors, cj))) continue;
          const std::size_t first = std::min(i, j), second = std::max(i, j);
          terms[first].factors = rest;
          terms.erase(terms.begin() + static_cast<std::ptrdiff_t>(second));
          return true;
        }
    }
  return false;
}

/// base^exponent of a factor.
std::pair<Ex, int> baseOf(const Ex& f) {
  if (f->kind == Kind::Pow) return {f->args[0], f->exponent};
  return {f, 1};
}

/// The factors common to all terms (each with its smallest exponent), in the first term's
/// order; the terms are divided by them.
std::vector<Ex> takeCommon(std::vector<Term>& terms) {
  std::vector<Ex> common;
  for (const Ex& f : terms[0].factors) {
    const auto [base, e0] = baseOf(f);
    int e = e0;
    for (std::size_t t = 1; t < terms.size() && e > 0; ++t) {
      int found = 0;
      for (const Ex& g : terms[t].factors) {
        const auto [b, eb] = baseOf(g);
        if (same(b, base)) found = eb;
      }
      e = std::min(e, found);
    }
    if (e > 0) common.push_back(power(base, e));
  }
  for (const Ex& c : common) {
    const auto [base, e] = baseOf(c);
    for (Term& t : terms)
      for (std::size_t k = 0; k < t.factors.size(); ++k) {
        const auto [b, eb] = baseOf(t.factors[k]);
        if (!same(b, base)) continue;
        if (eb == e)
          t.factors.erase(t.factors.begin() + static_cast<std::ptrdiff_t>(k));
        else
          t.factors[k] = power(base, eb - e);
        break;
      }
  }
  return common;
}

Ex simplifySum(const std::vector<Ex>& in) {
  const Ex flat = add(in);
  if (flat->kind != Kind::Add) return flat;
  std::vector<Term> terms;
  for (const Ex& t : flat->args) terms.push_back(split(t));
  terms = combineLike(terms);
  while (pythagoras(terms)) terms = combineLike(terms);
  if (terms.size() >= 2) {
    std::vector<Term> divided = terms;
    const std::vector<Ex> common = takeCommon(divided);
    if (!common.empty()) {
      long g = 0;
      bool negative = true;
      for (const Term& t : divided) {
        g = std::gcd(g, std::labs(t.coef));
        negative = negative && t.coef < 0;
      }
      if (negative) g = -g;
      std::vector<Ex> rest;
      for (const Term& t : divided) rest.push_back(join(t.coef / g, t.factors));
      std::vector<Ex> product{num(g), add(rest)};
      product.insert(product.end(), common.begin(), common.end());
      return mul(product);
    }
  }
  std::vector<Ex> out;
  for (const Term& t : terms) out.push_back(join(t.coef, t.factors));
  return add(out);
}

}  // namespace

Ex simplify(const Ex& e) {
  switch (e->kind) {
    case Kind::Int:
    case Kind::Symbol: return e;
    case Kind::Cos:
    case Kind::Sin: return node(e->kind, {simplify(e->args[0])});
    case Kind::Pow: return power(simplify(e->args[0]), e->exponent);
    case Kind::Mul:
    case Kind::Add: {
      std::vector<Ex> args;
      for (const Ex& a : e->args) args.push_back(simplify(a));
      return e->kind == Kind::Mul ? mul(args) : simplifySum(args);
    }
  }
  return e;
}

}  // namespace expr
}  // namespace exosim
