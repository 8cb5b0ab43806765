// exodyn::validate: every kind of model problem is reported with its link and field.
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include <exodyn/names.hpp>
#include <exodyn/validate.hpp>

#include "test_support.hpp"

namespace {
using exotest::makeLink;

bool has(const std::vector<exodyn::ModelIssue>& issues, int link, const std::string& field,
         const std::string& text) {
  for (const auto& is : issues)
    if (is.link == link && is.field == field && is.full().find(text) != std::string::npos) return true;
  return false;
}
}  // namespace

TEST_CASE("validate accepts sound chains and trees", "[validate]") {
  CHECK(exodyn::validate(exotest::makeModel({-1, 0, 1})).empty());
  CHECK(exodyn::validate(exotest::makeModel({-1, 0, 1, 0, 3})).empty());
  CHECK(exodyn::validate(exotest::makeModel({-1, 0, 1, -1, 3, 4})).empty());
  // com_ratio 0 is fine when something is distal to the link, 1 is fine anywhere.
  exodyn::Model m;
  m.addLink(makeLink("hip", exodyn::kBase, 2, 0.01, 0.0, 0.3));
  m.addLink(makeLink("leg", 0, 3, 0.02, 1.0, 0.5));
  CHECK(exodyn::validate(m).empty());
}

TEST_CASE("validate names the link, the field and the range", "[validate]") {
  exodyn::Model m;
  m.addLink(makeLink("thigh", exodyn::kBase, -1.0, 0.1, 0.4, 0.45));
  m.addLink(makeLink("shank", 0, 3.0, -0.1, 1.5, 0.0, -5.0, -1.0));
  m.addLink(makeLink("foot", 0, std::numeric_limits<double>::quiet_NaN(), 0.1, 0.5, 0.2));
  const auto issues = exodyn::validate(m);
  CHECK(has(issues, 0, "mass", "link 1 'thigh': mass must be > 0 [kg], found -1"));
  CHECK(has(issues, 1, "inertia", "link 2 'shank': inertia must be >= 0"));
  CHECK(has(issues, 1, "com_ratio", "com_ratio must be in [0, 1], found 1.5"));
  CHECK(has(issues, 1, "rest_length", "rest_length must be > 0 [m], found 0"));
  CHECK(has(issues, 1, "stiffness", "stiffness must be >= 0 [N/m]"));
  CHECK(has(issues, 1, "damping", "damping must be >= 0 [N s/m]"));
  CHECK(has(issues, 2, "mass", "mass must be a finite number, found nan"));
  CHECK(issues.size() == 7);
}

TEST_CASE("validate: topology errors", "[validate]") {
  exodyn::Model m;
  m.addLink(makeLink("a", 1, 1, 0.1, 0.5, 0.5));  // parent not earlier
  m.addLink(makeLink("a", 0, 1, 0.1, 0.5, 0.5));  // duplicate name
  m.addLink(makeLink("c", 7, 1, 0.1, 0.5, 0.5));  // no such link
  const auto issues = exodyn::validate(m);
  CHECK(has(issues, 0, "parent", "parent must be the base or an earlier link, found link 2 'a'"));
  CHECK(has(issues, 1, "name", "duplicate link name 'a'"));
  CHECK(has(issues, 2, "parent", "found index 7"));
  CHECK(has(exodyn::validate(exodyn::Model()), -1, "links", "no links"));
  exodyn::Model g = exotest::makeModel({-1});
  g.setGravity(Eigen::Vector3d(0, std::numeric_limits<double>::infinity(), 0));
  CHECK(has(exodyn::validate(g), -1, "gravity", "finite"));
}

TEST_CASE("validate: a mass matrix singular in every pose", "[validate]") {
  SECTION("a leaf with com_ratio 0 has no axial inertia") {
    exodyn::Model m;
    m.addLink(makeLink("thigh", exodyn::kBase, 7, 0.1, 0.4, 0.45));
    m.addLink(makeLink("shank", 0, 3, 0.05, 0.0, 0.4));
    CHECK(has(exodyn::validate(m), 1, "com_ratio", "singular in every pose"));
  }
  SECTION("com_ratio 0 and inertia 0 on a root with a point-mass child") {
    exodyn::Model m;
    m.addLink(makeLink("a", exodyn::kBase, 1, 0.0, 0.0, 0.5));
    m.addLink(makeLink("b", 0, 1, 0.0, 1.0, 0.5));
    const auto issues = exodyn::validate(m);
    REQUIRE(issues.size() == 1);
    CHECK(has(issues, -1, "links", "singular in every pose"));
  }
  SECTION("the same with a rotary inertia is regular") {
    exodyn::Model m;
    m.addLink(makeLink("a", exodyn::kBase, 1, 0.01, 0.0, 0.5));
    m.addLink(makeLink("b", 0, 1, 0.01, 1.0, 0.5));
    CHECK(exodyn::validate(m).empty());
  }
}

TEST_CASE("validate: each issue says which constraint it violates and what it found", "[validate]") {
  exodyn::Model m;
  m.addLink(makeLink("thigh", exodyn::kBase, -1.0, 0.1, 1.5, 0.45));
  m.addLink(makeLink("shank", 5, std::numeric_limits<double>::quiet_NaN(), 0.1, 0.5, 0.4));
  m.setGravity(Eigen::Vector3d(0, 0, std::numeric_limits<double>::infinity()));
  const auto issues = exodyn::validate(m);
  auto find = [&](int link, const std::string& field) -> const exodyn::ModelIssue& {
    for (const auto& is : issues)
      if (is.link == link && is.field == field) return is;
    FAIL("no issue for link " << link << " " << field);
    return issues.front();
  };
  const exodyn::ModelIssue& mass = find(0, "mass");
  CHECK(mass.kind == exodyn::ModelIssue::Kind::Range);
  CHECK(mass.constraint == "> 0");
  CHECK(mass.unit == "[kg]");
  CHECK(mass.has_value);
  CHECK(mass.value == -1.0);
  CHECK(mass.found == "-1");
  CHECK(mass.requirement() == "must be > 0 [kg]");
  CHECK(mass.message == "mass " + mass.requirement() + ", found " + mass.found);
  const exodyn::ModelIssue& ratio = find(0, "com_ratio");
  CHECK(ratio.constraint == "in [0, 1]");
  CHECK(ratio.unit.empty());
  CHECK(ratio.value == 1.5);
  const exodyn::ModelIssue& nan = find(1, "mass");
  CHECK(nan.constraint == "a finite number");
  CHECK(nan.has_value);
  CHECK(std::isnan(nan.value));
  const exodyn::ModelIssue& parent = find(1, "parent");
  CHECK(parent.kind == exodyn::ModelIssue::Kind::Topology);
  CHECK(parent.constraint == "the base or an earlier link");
  CHECK_FALSE(parent.has_value);
  CHECK(parent.found == "index 5");
  const exodyn::ModelIssue& g = find(-1, "gravity");
  CHECK(g.constraint == "finite");
  CHECK(g.component == 2);
  CHECK(g.label.empty());
  CHECK(g.message == "gravity must be finite, found inf");
  // Issues that are no violated constraint have none.
  exodyn::Model s;
  s.addLink(makeLink("thigh", exodyn::kBase, 7, 0.1, 0.4, 0.45));
  s.addLink(makeLink("shank", 0, 3, 0.05, 0.0, 0.4));
  const auto singular = exodyn::validate(s);
  REQUIRE(singular.size() == 1);
  CHECK(singular[0].kind == exodyn::ModelIssue::Kind::Singular);
  CHECK(singular[0].constraint.empty());
  CHECK(singular[0].requirement().empty());
}

TEST_CASE("names: links, coordinates, states and actuators", "[validate]") {
  CHECK(exodyn::linkLabel(1, "shank") == "link 2 'shank'");
  CHECK(exodyn::linkLabel(0, "") == "link 1");
  CHECK(exodyn::coordinateNames(2) ==
        std::vector<std::string>{"phi_1", "phi_2", "psi_1", "psi_2", "l_1", "l_2"});
  CHECK(exodyn::stateNames(2, {0, 1, 2, 3, 5}) ==
        std::vector<std::string>{"phi_1", "phi_2", "psi_1", "psi_2", "l_2", "dphi_1", "dphi_2",
                                 "dpsi_1", "dpsi_2", "dl_2"});
  CHECK(exodyn::torqueName(exodyn::Coordinate::Phi, 1) == "M_phi_2");
  CHECK(exodyn::torqueName(exodyn::Coordinate::Psi, 0) == "M_psi_1");
  CHECK(exodyn::axialForceName(2) == "Fa_3");
  CHECK(exodyn::lengthForceName(2) == "F_3");
}
