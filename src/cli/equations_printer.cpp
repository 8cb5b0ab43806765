// exosim — symbol names and expressions in each format of `exosim equations`
// (equations_internal.hpp): Unicode text, LaTeX/Markdown math, SymPy.
#include <cstdlib>
#include <string>
#include <utility>
#include <vector>

#include "equations_internal.hpp"

namespace exosim {
namespace equations_detail {

using expr::Kind;

const char* const kSubDigits[10] = {"₀", "₁", "₂", "₃", "₄", "₅", "₆", "₇", "₈", "₉"};
const char* const kSupDigits[10] = {"⁰", "¹", "²", "³", "⁴", "⁵", "⁶", "⁷", "⁸", "⁹"};

std::string digitsWith(int v, const char* const table[]) {
  std::string s;
  for (char ch : std::to_string(v)) s += table[ch - '0'];
  return s;
}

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

std::string Printer::print(const Ex& e) const {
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

std::vector<std::pair<bool, std::string>> Printer::terms(const Ex& e) const {
  std::vector<std::pair<bool, std::string>> out;
  if (e->kind == Kind::Add)
    for (const Ex& t : e->args) out.emplace_back(isNegative(t), body(t));
  else
    out.emplace_back(isNegative(e), body(e));
  return out;
}

namespace {

/// The name of each symbol in the three notations: '#' stands for the link number (SymPy
/// "_k", text subscript digits, TeX the digits), '|' for a comma between two link numbers
/// from link 10 on ("μ₁₀,₁₀").
struct SymbolName {
  Sym sym;
  const char *sympy, *text, *tex;
};

const SymbolName kSymbolNames[] = {
    {Sym::MuDiag, "mu##", "μ#|#", "\\mu_{#|#}"},
    {Sym::Gamma, "gamma#", "γ#", "\\gamma_{#}"},
    {Sym::Mass, "m#", "m#", "m_{#}"},
    {Sym::ComRatio, "n#", "n#", "n_{#}"},
    {Sym::Inertia, "I#", "I#", "I_{#}"},
    {Sym::Stiffness, "k#", "k#", "k_{#}"},
    {Sym::Damping, "c#", "c#", "c_{#}"},
    {Sym::Gravity, "g", "g", "g"},
    {Sym::GravityX, "g_x", "g_x", "g_{x}"},
    {Sym::GravityY, "g_y", "g_y", "g_{y}"},
    {Sym::GravityZ, "g_z", "g_z", "g_{z}"},
    {Sym::Length, "l#", "l#", "l_{#}"},
    {Sym::RestLength, "l0#", "l0#", "l_{0,#}"},
    {Sym::LengthRate, "ld#", "l̇#", "\\dot{l}_{#}"},
    {Sym::PhiRate, "phid#", "φ̇#", "\\dot{\\varphi}_{#}"},
    {Sym::PsiRate, "psid#", "ψ̇#", "\\dot{\\psi}_{#}"},
    {Sym::PhiAcc, "phidd#", "φ̈#", "\\ddot{\\varphi}_{#}"},
    {Sym::PsiAcc, "psidd#", "ψ̈#", "\\ddot{\\psi}_{#}"},
    {Sym::LengthAcc, "ldd#", "l̈#", "\\ddot{l}_{#}"},
    {Sym::Phi, "phi#", "φ#", "\\varphi_{#}"},
    {Sym::Psi, "psi#", "ψ#", "\\psi_{#}"},
    {Sym::TorquePhi, "M_phi#", "Mφ#", "M_{\\varphi #}"},
    {Sym::TorquePsi, "M_psi#", "Mψ#", "M_{\\psi #}"},
    {Sym::AxialForce, "Fa#", "Fa#", "F^{a}_{#}"},
    {Sym::LengthForce, "F#", "F#", "F_{#}"},
};

}  // namespace

std::string Printer::symbol(Sym s, int link) const {
  const int k = link + 1;  // links are numbered from 1 in every output
  const char* pattern = "?";
  for (const SymbolName& n : kSymbolNames)
    if (n.sym == s) pattern = sympy() ? n.sympy : text() ? n.text : n.tex;
  const std::string number = sympy() ? "_" + std::to_string(k) : text() ? digitsWith(k, kSubDigits) : std::to_string(k);
  std::string name;
  for (const char* c = pattern; *c; ++c) {
    if (*c == '#')
      name += number;
    else if (*c == '|')
      name += k >= 10 ? "," : "";
    else
      name += *c;
  }
  return name;
}

std::string Printer::paren(const std::string& s) const {
  return tex() ? "\\left(" + s + "\\right)" : "(" + s + ")";
}

bool Printer::isNegative(const Ex& e) {
  if (e->kind == Kind::Int) return e->value < 0;
  return e->kind == Kind::Mul && e->args[0]->kind == Kind::Int && e->args[0]->value < 0;
}

std::string Printer::sup(int k) const {
  if (text()) return digitsWith(k, kSupDigits);
  if (sympy()) return "**" + std::to_string(k);
  return "^{" + std::to_string(k) + "}";
}

std::string Printer::body(const Ex& e) const {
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

std::string Printer::factor(const Ex& f) const { return f->kind == Kind::Add ? paren(print(f)) : body(f); }

std::string Printer::trig(const Ex& e, int exponent) const {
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

}  // namespace equations_detail
}  // namespace exosim
