// Unit tests of the symbolic equations (src/cli/equations.hpp, docs/equations.md): option
// parsing and the printed form of single elements, written out by hand from docs/model.md.
#include <catch2/catch.hpp>

#include <string>
#include <vector>

#include "equations.hpp"

using exosim::EquationsFormat;
using exosim::SymbolicGravity;

namespace {

bool has(const std::string& text, const std::string& line) { return text.find(line) != std::string::npos; }

}  // namespace

TEST_CASE("equations: --parents is 1-based with 0 for the base, each parent an earlier link") {
  std::vector<int> p;
  std::string error;
  REQUIRE(exosim::parseParentsOption("0,1,2,0,4,5", &p, &error));
  CHECK(p == std::vector<int>{-1, 0, 1, -1, 3, 4});
  REQUIRE(exosim::parseParentsOption("0", &p, &error));
  CHECK(p == std::vector<int>{-1});
  CHECK_FALSE(exosim::parseParentsOption("0,2", &p, &error));
  CHECK(has(error, "link 2 has parent 2"));
  CHECK_FALSE(exosim::parseParentsOption("", &p, &error));
  CHECK_FALSE(exosim::parseParentsOption("0,,1", &p, &error));
  CHECK_FALSE(exosim::parseParentsOption("0, 1", &p, &error));
  CHECK_FALSE(exosim::parseParentsOption("0,1,", &p, &error));
  std::string many = "0";
  for (int i = 1; i < exosim::kEquationsMaxLinks; ++i) many += "," + std::to_string(i);
  REQUIRE(exosim::parseParentsOption(many, &p, &error));
  CHECK(p.size() == std::size_t(exosim::kEquationsMaxLinks));
  CHECK_FALSE(exosim::parseParentsOption(many + ",1", &p, &error));
  CHECK(has(error, "more than 50 links"));
}

TEST_CASE("equations: gravity options and a config's gravity in symbols") {
  SymbolicGravity g;
  std::string error;
  REQUIRE(exosim::parseGravityOption("-x", &g, &error));
  CHECK((g.kind == SymbolicGravity::Kind::Axis && g.axis == 0 && g.sign == -1));
  REQUIRE(exosim::parseGravityOption("z", &g, &error));
  CHECK((g.axis == 2 && g.sign == 1));
  REQUIRE(exosim::parseGravityOption("vector", &g, &error));
  CHECK(g.kind == SymbolicGravity::Kind::Vector);
  CHECK_FALSE(exosim::parseGravityOption("down", &g, &error));
  CHECK(exosim::symbolicGravityOf({0, 0, -9.81}).kind == SymbolicGravity::Kind::Axis);
  CHECK(exosim::symbolicGravityOf({-9.81, 0, 0}).axis == 0);
  CHECK(exosim::symbolicGravityOf({0, 0, 0}).kind == SymbolicGravity::Kind::None);
  CHECK(exosim::symbolicGravityOf({0.5, -0.3, -9.7}).kind == SymbolicGravity::Kind::Vector);
}

TEST_CASE("equations: one link prints docs/model.md section 10, term by term") {
  const std::string t = exosim::printEquations(exosim::chainSystem(1), EquationsFormat::Text);
  // (8)-(10) with μ₁₁ = m₁ n₁², γ₁ = m₁ n₁ (docs/model.md §10), as the text format writes them.
  CHECK(has(t, "μ₁₁ = m₁ n₁²   (M1)"));
  CHECK(has(t, "γ₁ = m₁ n₁   (M2)"));
  CHECK(has(t, "(φ₁)  (I₁ + μ₁₁ l₁²) cos²ψ₁ φ̈₁ + 2 μ₁₁ l₁ cos²ψ₁ l̇₁ φ̇₁ − 2 (I₁ + μ₁₁ l₁²) cos ψ₁ sin ψ₁ φ̇₁ ψ̇₁ = Mφ₁"));
  CHECK(has(t, "(ψ₁)  (I₁ + μ₁₁ l₁²) ψ̈₁ + (I₁ + μ₁₁ l₁²) cos ψ₁ sin ψ₁ φ̇₁² + 2 μ₁₁ l₁ l̇₁ ψ̇₁ + γ₁ g l₁ cos ψ₁ = Mψ₁"));
  CHECK(has(t, "(l₁)  μ₁₁ l̈₁ − μ₁₁ l₁ cos²ψ₁ φ̇₁² − μ₁₁ l₁ ψ̇₁² + γ₁ g sin ψ₁ + k₁ (l₁ − l0₁) + c₁ l̇₁ = Fa₁"));
  // (9) of the seed has l̇ φ̇ where l̇ ψ̇ belongs (docs/model.md §11): no such term.
  CHECK_FALSE(has(t, "l̇₁ φ̇₁ + γ₁"));
}

TEST_CASE("equations: two links, the elements of docs/model.md's rules") {
  const std::string t = exosim::printEquations(exosim::chainSystem(2), EquationsFormat::Text);
  CHECK(has(t, "μ₁₁ = m₁ n₁² + m₂   (M1)"));
  CHECK(has(t, "γ₁ = m₁ n₁ + m₂   (M2)"));
  CHECK(has(t, "A_φ[1,2] = γ₂ l₁ l₂ cos ψ₁ cos ψ₂ cos(φ₁ − φ₂)   (M4)"));
  CHECK(has(t, "C_φ[1,2] = −γ₂ l₁ cos ψ₁ cos ψ₂ sin(φ₁ − φ₂)   (M6)"));
  CHECK(has(t, "A_l[1,2] = γ₂ (cos ψ₁ cos ψ₂ cos(φ₁ − φ₂) + sin ψ₁ sin ψ₂)   (M9)"));
  CHECK(has(t, "E_l[1,2] = −γ₂ l₂ (cos ψ₁ cos ψ₂ cos(φ₁ − φ₂) + sin ψ₁ sin ψ₂)   (V12)"));
  CHECK(has(t, "H_l[2,1] = γ₂ cos ψ₂ cos ψ₁ sin(φ₂ − φ₁)   (V14)"));
  CHECK(has(t, "K_ψ[2] = γ₂ g l₂ cos ψ₂   (G1)"));
}

TEST_CASE("equations: links on different branches have no coupling terms") {
  exosim::EquationsSystem s = exosim::chainSystem(3);
  s.parents = {-1, 0, 0};  // links 2 and 3 both on link 1
  const std::string t = exosim::printEquations(s, EquationsFormat::Text);
  CHECK(has(t, "A_φ[1,3] = γ₃"));
  CHECK_FALSE(has(t, "A_φ[2,3]"));
  CHECK_FALSE(has(t, "D_ψ[3,2]"));
  CHECK(has(t, "μ₁₁ = m₁ n₁² + m₂ + m₃   (M1)"));
  CHECK(has(t, "μ₂₂ = m₂ n₂²   (M1)"));
}

TEST_CASE("equations: a config's springs, dampers and prescribed lengths decide the S and R terms") {
  exosim::EquationsSystem s = exosim::chainSystem(2);
  s.spring = {false, true};
  s.damper = {true, true};
  s.prescribed = {false, true};
  s.gravity.kind = SymbolicGravity::Kind::None;
  const std::string t = exosim::printEquations(s, EquationsFormat::Text);
  CHECK_FALSE(has(t, "S_l[1]"));
  CHECK_FALSE(has(t, "S_l[2]"));  // prescribed: no spring in the system
  CHECK(has(t, "R_l[1] = c₁ l̇₁   (S2)"));
  CHECK_FALSE(has(t, "R_l[2]"));
  CHECK(has(t, "= F₂"));
  CHECK(has(t, "K_φ = 0"));
  const std::string py = exosim::printEquations(s, EquationsFormat::Sympy);
  CHECK(has(py, "prescribed = [1]"));
  CHECK(has(py, "gravity_vector = sp.Matrix([0, 0, 0])"));
}
