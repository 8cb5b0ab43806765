// exosim — the symbolic scalar of `exosim equations` (docs/equations.md): an expression tree
// (integers, symbols, sums, products, integer powers, cos, sin) and `Symbolic`, a value type
// over it with the operators the element rules of include/exodyn/rules/ use (S(0), S(2),
// + − * and unary −). The printer evaluates those rules on Symbolic, so the printed
// equations are the library's formulas, not a second copy of them.
//
// The constructors simplify as they build: mul() and add() flatten, fold integers, merge
// equal factors into powers and drop zeros, so a rule whose factor is 0 (gravity along an
// axis, sin Δ = 0 on the diagonal) leaves no term; products keep a fixed factor order
// (factorRank, docs/equations.md "Reading the output"). simplify() is the further pass the
// printer applies to the diagonal (Δ = 0) elements only.
#pragma once

#include <memory>
#include <vector>

namespace exosim {

namespace expr {

/// The symbols of the printed equations (their names per format: equations_printer.cpp).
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

/// One node; shared and immutable once built.
struct Node {
  Kind kind = Kind::Int;
  long value = 0;       // Int
  Sym sym = Sym::Mass;  // Symbol
  int link = 0;         // Symbol: 0-based link (unused for g, g_x, ...)
  int exponent = 1;     // Pow
  std::vector<Ex> args;
};

Ex num(long v);
Ex sym(Sym s, int link = 0);
bool isZero(const Ex& e);
/// Structural equality.
bool same(const Ex& a, const Ex& b);
/// The place of a factor in a printed product (equal ranks keep the order written).
int factorRank(const Ex& e);

/// A product: flattened, integer factors folded into one leading coefficient, equal factors
/// merged into powers, 0 if any factor is 0, factors stably ordered by factorRank.
Ex mul(const std::vector<Ex>& factors);
/// A sum: flattened, integers folded into one trailing constant, zeros dropped.
Ex add(const std::vector<Ex>& terms);
/// mul(−1, e).
Ex neg(const Ex& e);
Ex power(const Ex& e, int k);
Ex cosOf(const Ex& e);
Ex sinOf(const Ex& e);

/// The presentation pass for the diagonal (Δ = 0) elements, bottom up: in every sum, like
/// terms combine (products equal as multisets of factors: sin ψ cos ψ − cos ψ sin ψ = 0),
/// k X sin²a + k X cos²a = k X, and the factors common to all terms come out in front of
/// the rest (I cos ψ sin ψ + μ l² sin ψ cos ψ = (I + μ l²) cos ψ sin ψ, with the factor
/// order of the first term and the common sign: −I c s − μ l² c s = −(I + μ l²) c s).
Ex simplify(const Ex& e);

}  // namespace expr

/// A scalar whose arithmetic builds expressions: the element rules of include/exodyn/rules/
/// are templates in their scalar, and `exosim equations` instantiates them on this type.
/// a − b is add(a, neg(b)) and −a is mul(−1, a), so printed forms keep their signs as written.
class Symbolic {
 public:
  Symbolic() : e_(expr::num(0)) {}
  explicit Symbolic(int v) : e_(expr::num(v)) {}
  explicit Symbolic(expr::Ex e) : e_(std::move(e)) {}

  /// A model symbol (of link `link`, 0-based).
  static Symbolic symbol(expr::Sym s, int link = 0) { return Symbolic(expr::sym(s, link)); }

  const expr::Ex& ex() const { return e_; }
  bool isZero() const { return expr::isZero(e_); }

  Symbolic& operator+=(const Symbolic& b) { return *this = Symbolic(expr::add({e_, b.e_})); }
  Symbolic& operator-=(const Symbolic& b) { return *this = Symbolic(expr::add({e_, expr::neg(b.e_)})); }
  Symbolic& operator*=(const Symbolic& b) { return *this = Symbolic(expr::mul({e_, b.e_})); }

 private:
  expr::Ex e_;
};

inline Symbolic operator+(Symbolic a, const Symbolic& b) { return a += b; }
inline Symbolic operator-(Symbolic a, const Symbolic& b) { return a -= b; }
inline Symbolic operator*(Symbolic a, const Symbolic& b) { return a *= b; }
inline Symbolic operator-(const Symbolic& a) { return Symbolic(expr::neg(a.ex())); }
inline Symbolic cos(const Symbolic& a) { return Symbolic(expr::cosOf(a.ex())); }
inline Symbolic sin(const Symbolic& a) { return Symbolic(expr::sinOf(a.ex())); }
/// Structural equality of the expressions (not mathematical equality).
inline bool same(const Symbolic& a, const Symbolic& b) { return expr::same(a.ex(), b.ex()); }

}  // namespace exosim
