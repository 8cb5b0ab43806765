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

std::string Printer::symbol(Sym s, int link) const {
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
