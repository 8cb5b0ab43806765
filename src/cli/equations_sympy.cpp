// exosim — the SymPy script of `exosim equations` (docs/equations.md, "The sympy format"),
// from the Equations of equations_build.cpp (equations_internal.hpp).
#include <sstream>
#include <string>
#include <vector>

#include "equations_internal.hpp"

namespace exosim {
namespace equations_detail {

using expr::isZero;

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

}  // namespace equations_detail
}  // namespace exosim
