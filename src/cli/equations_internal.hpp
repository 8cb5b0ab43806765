// exosim — the parts of `exosim equations` (equations.hpp), shared by its files:
//   symbolic.hpp/.cpp       the expression tree and the symbolic scalar
//   equations_build.cpp     rules → symbols: the element rules of include/exodyn/rules/
//                           evaluated on Symbolic (the Equations below)
//   equations_printer.cpp   symbol names and expressions in each format (Printer)
//   equations_writers.cpp   the text, LaTeX and Markdown documents
//   equations_sympy.cpp     the SymPy script
//   equations.cpp           the options and the system printed (equations.hpp)
#pragma once

#include <cstddef>
#include <string>
#include <utility>
#include <vector>

#include "equations.hpp"
#include "symbolic.hpp"

namespace exosim {
namespace equations_detail {

using expr::Ex;
using expr::Sym;

// ---- The equations (equations_build.cpp) ------------------------------------------------

enum Coord { kPhi = 0, kPsi = 1, kLen = 2 };

/// The velocity matrices of docs/model.md §4.3, in the order of the matrix form
/// (the same numbering as exodyn::rules::VelocityMatrix).
enum Rate { kD = 0, kE, kG, kH, kF };
extern const char* const kRateLetter[5];

/// An element and the rule it comes from.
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

/// Every element of the system by the rules of include/exodyn/rules/, on Symbolic.
Equations buildEquations(const EquationsSystem& system);

// ---- Printing expressions (equations_printer.cpp) ---------------------------------------

extern const char* const kSubDigits[10];
extern const char* const kSupDigits[10];
std::string digitsWith(int v, const char* const table[]);
/// Display width of UTF-8 text: code points, less combining marks (U+0300–U+036F).
std::size_t displayWidth(const std::string& s);

class Printer {
 public:
  explicit Printer(EquationsFormat f) : f_(f) {}

  bool text() const { return f_ == EquationsFormat::Text; }
  bool sympy() const { return f_ == EquationsFormat::Sympy; }
  bool tex() const { return f_ == EquationsFormat::Latex || f_ == EquationsFormat::Markdown; }
  const char* minus() const { return text() ? "−" : "-"; }

  /// An expression, with its sign.
  std::string print(const Ex& e) const;
  /// The top-level terms of a sum (one for anything else): (negative, the term's magnitude).
  std::vector<std::pair<bool, std::string>> terms(const Ex& e) const;
  std::string symbol(Sym s, int link) const;
  std::string paren(const std::string& s) const;

 private:
  static bool isNegative(const Ex& e);
  std::string sup(int k) const;
  /// The magnitude of e (its sign is printed by the caller).
  std::string body(const Ex& e) const;
  std::string factor(const Ex& f) const;
  std::string trig(const Ex& e, int exponent) const;

  EquationsFormat f_;
};

/// Joins terms into lines of at most `width` (display columns, text) or `width` source
/// characters (TeX), each line after the first starting with its sign.
std::vector<std::string> wrapTerms(const Printer& p, const Ex& sum, const std::string& tail,
                                   std::size_t width);

// ---- The documents (equations_writers.cpp, equations_sympy.cpp) -------------------------

extern const char* const kCoordText[3];
extern const char* const kCoordTex[3];
extern const char* const kCoordPy[3];
extern const char* const kEquationNumber[3];
/// The paper's letter of mass block (row r, column c): A own coordinate, then B, C.
char massLetter(int r, int c);
/// One line, no control characters (a name in a text line or a Python comment).
std::string oneLine(const std::string& s);

/// The shared description of the system, in words for each writer.
struct Describe {
  const EquationsSystem& s;

  std::string title() const;
  /// g in one of the formats.
  std::string gravity(const Printer& p) const;
  std::string gravityWords() const;
  std::string parent(int i) const;
  std::string name(int i) const;
  /// "spring k_1, damper c_1" / "prescribed length ..." in one of the formats.
  std::string terms(const Printer& p, int i, bool with_math_delims) const;
};

std::string writeText(const EquationsSystem& s, const Equations& eq);
std::string writeTex(const EquationsSystem& s, const Equations& eq, bool markdown, bool fragment);
std::string writeSympy(const EquationsSystem& s, const Equations& eq);

}  // namespace equations_detail
}  // namespace exosim
