// exosim — the text, LaTeX and Markdown documents of `exosim equations` (docs/equations.md),
// from the Equations of equations_build.cpp (equations_internal.hpp).
#include <sstream>
#include <string>
#include <tuple>
#include <vector>

#include "equations_internal.hpp"
#include "json.hpp"

namespace exosim {
namespace equations_detail {

using expr::isZero;

const char* const kRateLetter[5] = {"D", "E", "G", "H", "F"};
const char* const kCoordText[3] = {"φ", "ψ", "l"};
const char* const kCoordTex[3] = {"\\varphi", "\\psi", "l"};
const char* const kCoordPy[3] = {"phi", "psi", "l"};
/// The paper's letter of mass block (row r, column c): A own coordinate, then B, C.
char massLetter(int r, int c) {
  static const char letters[3][3] = {{'A', 'B', 'C'}, {'B', 'A', 'C'}, {'B', 'C', 'A'}};
  return letters[r][c];
}
const char* const kEquationNumber[3] = {"13", "14", "15"};

namespace {

std::string number(double v) { return shortestDecimal(v); }

}  // namespace

/// One line characters (a name in a text line or a Python comment).
std::string oneLine(const std::string& s) {
  std::string o;
  for (char ch : s) o += (static_cast<unsigned char>(ch) < 0x20 || ch == 0x7f) ? ' ' : ch;
  return o;
}

std::string Describe::title() const {
  const int n = s.nlinks();
  bool chain = true;
  for (int i = 0; i < n; ++i) chain = chain && s.parents[i] == i - 1;
  std::string kind = n == 1 ? "a single link" : "a " + std::to_string(n) + "-link " + (chain ? "chain" : "tree");
  return kind + " (" + s.origin + ")";
}

std::string Describe::gravity(const Printer& p) const {
  const auto& g = s.gravity;
  if (g.kind == SymbolicGravity::Kind::None) return "";
  if (g.kind == SymbolicGravity::Kind::Vector)
    return "(" + p.symbol(Sym::GravityX, 0) + ", " + p.symbol(Sym::GravityY, 0) + ", " + p.symbol(Sym::GravityZ, 0) + ")";
  std::string c[3] = {"0", "0", "0"};
  c[g.axis] = (g.sign < 0 ? std::string(p.minus()) : "") + "g";
  return "(" + c[0] + ", " + c[1] + ", " + c[2] + ")";
}

std::string Describe::gravityWords() const {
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

std::string Describe::parent(int i) const {
  const int p = s.parents[i];
  if (p < 0) return "base";
  return std::to_string(p + 1);
}

std::string Describe::name(int i) const {
  return s.names.empty() ? std::string() : s.names[static_cast<std::size_t>(i)];
}

std::string Describe::terms(const Printer& p, int i, bool with_math_delims) const {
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

namespace {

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


}  // namespace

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

}  // namespace equations_detail
}  // namespace exosim
