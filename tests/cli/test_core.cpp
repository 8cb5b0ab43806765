// Unit tests of exosim_core: key paths, suggestions, number formatting, the config
// loader (values, defaults, marks, collected errors) and evaluate().
#define CATCH_CONFIG_MAIN
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdlib>
#include <limits>
#include <random>
#include <string>

#include <exodyn/dynamics.hpp>
#include <exodyn/energy.hpp>

#include "config.hpp"
#include "diagnostics.hpp"
#include "eval.hpp"
#include "json.hpp"
#include "key_path.hpp"
#include "output_file.hpp"
#include "table_csv.hpp"

#include <cstdio>
#include <fstream>
#include <sstream>
#include <unistd.h>

using exosim::KeyPath;

namespace {

const char* const kTree = R"(schema_version: 1
gravity: [0.5, -0.3, -9.7]
links:
  - name: pelvis
    mass: 10.0
    inertia: 0.08
    com_ratio: 0.6
    rest_length: 0.2
    stiffness: 2.0e4
    damping: 3.0
    initial: {phi: 0.3, psi: 0.9, length: 0.21, phi_rate: 0.4, psi_rate: -0.2, length_rate: 0.01}
    force: {phi: 1.5, psi: -2.5, axial: 30.0}
  - name: left
    mass: 4.0
    inertia: 0.05
    com_ratio: 0.45
    rest_length: 0.8
  - name: right
    parent: pelvis
    mass: 3.5
    inertia: 0.04
    com_ratio: 0.4
    rest_length: 0.75
    initial: {psi: -1.3}
)";

exosim::Config load(const std::string& text) {
  exosim::LoadResult r = exosim::loadConfig(text, "test.yaml");
  INFO([&] {
    std::string all;
    for (const auto& l : r.diagnostics.lines()) all += l + "\n";
    return all;
  }());
  REQUIRE(r.ok());
  return *r.config;
}

std::vector<std::string> errors(const std::string& text) {
  exosim::LoadResult r = exosim::loadConfig(text, "test.yaml");
  REQUIRE_FALSE(r.ok());
  return r.diagnostics.lines();
}

}  // namespace

TEST_CASE("key paths are written as jq writes them, without the leading dot") {
  CHECK(KeyPath().str() == ".");
  CHECK(KeyPath().key("links").index(1).key("mass").str() == "links[1].mass");
  CHECK(KeyPath().key("links").index(0).key("initial").key("psi").str() == "links[0].initial.psi");
  CHECK(KeyPath().key("gravity").index(2).str() == "gravity[2]");
  CHECK(KeyPath().key("links").index(0).key("foo bar").str() == "links[0][\"foo bar\"]");
  CHECK(KeyPath().key("a\"b").str() == "[\"a\\\"b\"]");
  CHECK(KeyPath().key("links").index(3).parent().str() == "links");

  for (const char* text : {"links[1].mass", "gravity[2]", "links[0][\"foo bar\"].x", "schema_version"}) {
    const auto p = KeyPath::parse(text);
    REQUIRE(p);
    CHECK(p->str() == text);
  }
  CHECK(KeyPath::parse(".links[1].mass")->str() == "links[1].mass");
  std::string why;
  for (const char* bad : {"", "links..mass", "links[x]", "links[1", "links.", "a b", "links[0]mass"}) {
    INFO(bad);
    CHECK_FALSE(KeyPath::parse(bad, &why));
    CHECK_FALSE(why.empty());
  }
}

TEST_CASE("misspelt keys get a suggestion, unrelated words none") {
  const std::vector<std::string> keys = {"name", "parent", "mass", "inertia", "com_ratio",
                                         "rest_length", "stiffness", "damping", "initial", "force"};
  CHECK(exosim::didYouMean("stifness", keys) == "stiffness");
  CHECK(exosim::didYouMean("Mass", keys) == "mass");
  CHECK(exosim::didYouMean("comratio", keys) == "com_ratio");
  CHECK(exosim::didYouMean("rest_lenght", keys) == "rest_length");
  CHECK(exosim::didYouMean("intertia", keys) == "inertia");
  CHECK(exosim::didYouMean("com", keys) == "com_ratio");      // the only key containing it
  CHECK(exosim::didYouMean("length", keys) == "rest_length");
  CHECK(exosim::didYouMean("colour", keys).empty());
  CHECK(exosim::didYouMean("x", keys).empty());
  CHECK(exosim::editDistance("abcd", "abdc") == 1);  // a transposition
  CHECK(exosim::editDistance("", "abc") == 3);
}

TEST_CASE("numbers are printed so that they read back exactly, as valid JSON") {
  CHECK(exosim::JsonWriter::number(3.0) == "3");
  CHECK(exosim::JsonWriter::number(0.1) == "0.1");
  CHECK(exosim::JsonWriter::number(-1.0) == "-1");
  CHECK(exosim::JsonWriter::number(1e5) == "1e+05");
  CHECK(exosim::JsonWriter::number(-0.0) == "-0");
  CHECK_THROWS(exosim::JsonWriter::number(std::numeric_limits<double>::quiet_NaN()));
  CHECK_THROWS(exosim::JsonWriter::number(std::numeric_limits<double>::infinity()));

  std::mt19937_64 rng(12345);
  std::uniform_real_distribution<double> mantissa(-1.0, 1.0);
  std::uniform_int_distribution<int> exponent(-300, 300);
  for (int k = 0; k < 20000; ++k) {
    const double v = std::ldexp(mantissa(rng), exponent(rng) * 3);
    if (!std::isfinite(v)) continue;
    const std::string t = exosim::JsonWriter::number(v);
    CHECK(std::strtod(t.c_str(), nullptr) == v);
    // JSON's grammar: -? int frac? exp?, no leading '+', no bare '.'.
    CHECK(t.find_first_not_of("-0123456789.e+") == std::string::npos);
    CHECK(t[0] != '.');
    CHECK(t[0] != '+');
  }
  for (double v : {5e-324, 2.2250738585072014e-308, 1.7976931348623157e308, 6.123233995736766e-17})
    CHECK(std::strtod(exosim::JsonWriter::number(v).c_str(), nullptr) == v);

  CHECK(exosim::JsonWriter::string("a\"b\\c\n\x01") == "\"a\\\"b\\\\c\\n\\u0001\"");
}

TEST_CASE("the loader fills the model, the state in block order and the forces") {
  const exosim::Config c = load(kTree);
  const exodyn::Model& m = c.model;
  REQUIRE(m.nlinks() == 3);
  CHECK(c.names == std::vector<std::string>{"pelvis", "left", "right"});
  CHECK(m.gravity() == Eigen::Vector3d(0.5, -0.3, -9.7));
  CHECK(m.link(0).parent == exodyn::kBase);
  CHECK(m.link(1).parent == 0);  // default: the previous link
  CHECK(m.link(2).parent == 0);  // by name
  CHECK(m.link(0).mass == 10.0);
  CHECK(m.link(0).inertia == 0.08);
  CHECK(m.link(0).com_ratio == 0.6);
  CHECK(m.link(0).rest_length == 0.2);
  CHECK(m.link(0).stiffness == 2.0e4);
  CHECK(m.link(0).damping == 3.0);
  CHECK(m.link(1).stiffness == 0.0);  // defaults
  CHECK(m.link(1).damping == 0.0);

  CHECK(c.q[m.idxPhi(0)] == 0.3);
  CHECK(c.q[m.idxPsi(0)] == 0.9);
  CHECK(c.q[m.idxLength(0)] == 0.21);
  CHECK(c.qd[m.idxPhi(0)] == 0.4);
  CHECK(c.qd[m.idxPsi(0)] == -0.2);
  CHECK(c.qd[m.idxLength(0)] == 0.01);
  CHECK(c.Q[m.idxPhi(0)] == 1.5);
  CHECK(c.Q[m.idxPsi(0)] == -2.5);
  CHECK(c.Q[m.idxLength(0)] == 30.0);
  CHECK(c.inputs[0].axial_force.kind == exodyn::Signal::Kind::Constant);
  CHECK(c.inputs[0].axial_force.offset == 30.0);
  CHECK(c.inputs[0].torque_psi.kind == exodyn::Torque::Kind::Signal);
  CHECK(c.inputs[0].torque_psi.signal.offset == -2.5);
  CHECK(c.inputs[0].length_mode == exodyn::LengthMode::Elastic);
  CHECK(c.inputs[1].torque_phi.isZero());
  // left: no initial, no force: lengths default to rest_length, the rest to 0.
  CHECK(c.q[m.idxLength(1)] == 0.8);
  CHECK(c.q[m.idxPsi(1)] == 0.0);
  CHECK(c.qd.segment(0, 9).cwiseAbs().maxCoeff() == 0.4);
  CHECK(c.Q[m.idxPsi(1)] == 0.0);
  CHECK(c.q[m.idxPsi(2)] == -1.3);
  CHECK(c.q[m.idxLength(2)] == 0.75);
  CHECK(c.coordinateNames() ==
        std::vector<std::string>{"phi_1", "phi_2", "phi_3", "psi_1", "psi_2", "psi_3", "l_1", "l_2", "l_3"});
}

TEST_CASE("defaults: names link1, link2, ..., a chain from the base, the default gravity") {
  const exosim::Config c = load(
      "links:\n"
      "  - {mass: 1, inertia: 0.1, com_ratio: 0.5, rest_length: 1}\n"
      "  - {mass: 1, inertia: 0.1, com_ratio: 0.5, rest_length: 2}\n"
      "  - {mass: 1, inertia: 0.1, com_ratio: 0.5, rest_length: 3, parent: link1}\n");
  CHECK(c.names == std::vector<std::string>{"link1", "link2", "link3"});
  CHECK(c.model.link(0).parent == exodyn::kBase);
  CHECK(c.model.link(1).parent == 0);
  CHECK(c.model.link(2).parent == 0);
  CHECK(c.model.gravity() == Eigen::Vector3d(0, 0, -9.81));
  CHECK(c.schema_version == 1);
  CHECK(c.q == (Eigen::VectorXd(9) << 0, 0, 0, 0, 0, 0, 1, 2, 3).finished());
  CHECK(c.qd.isZero(0));
  CHECK(c.Q.isZero(0));
}

TEST_CASE("source marks: every key that was read, and the link for a defaulted key") {
  const exosim::Config c = load(kTree);
  const auto mark = [&](const char* path) { return c.marks.find(*KeyPath::parse(path)); };
  CHECK(mark("gravity").line == 2);
  CHECK(mark("gravity").column == 10);
  CHECK(mark("gravity[2]").column == 22);
  CHECK(mark("links[0].mass").line == 5);
  CHECK(mark("links[0].mass").column == 11);
  CHECK(mark("links[0].initial.psi").line == 11);
  CHECK(mark("links[0].initial.psi").column == 30);
  // links[1] has no stiffness: its mark is the link's.
  CHECK_FALSE(c.marks.contains(*KeyPath::parse("links[1].stiffness")));
  CHECK(mark("links[1].stiffness").line == 13);
  CHECK(mark("links[1].stiffness").column == 5);
}

TEST_CASE("every error is collected, located and sorted by position") {
  // The range error (exodyn::validate, found last) precedes the loader's own errors.
  const auto e = errors(
      "links:\n"
      "  - mass: -1\n"
      "    inertia: x\n"
      "    com_ratio: 0.5\n"
      "    rest_length: 1\n"
      "    dampign: 1\n"
      "gravity: [0, 0]\n");
  REQUIRE(e.size() == 4);
  CHECK(e[0] == "test.yaml:2:11: links[0].mass: must be > 0 [kg], found -1");
  CHECK(e[1] == "test.yaml:3:14: links[0].inertia: expected a number [kg m^2], found the string 'x'");
  CHECK(e[2] == "test.yaml:6:5: links[0].dampign: unknown key 'dampign'; did you mean 'damping'?");
  CHECK(e[3].rfind("test.yaml:7:10: gravity: expected a sequence of 3 numbers", 0) == 0);
}

TEST_CASE("duplicate keys are found although yaml-cpp's lookups see only the first") {
  const auto e = errors("links:\n  - {mass: 1, inertia: 0, com_ratio: 0.5, rest_length: 1, mass: 2}\n");
  REQUIRE(e.size() == 1);
  CHECK(e[0] == "test.yaml:2:59: links[0].mass: duplicate key 'mass' (first at line 2, column 6)");
}

TEST_CASE("a value that failed to read does not also draw exodyn::validate messages") {
  // com_ratio unreadable and inertia 0: the singular-matrix test would be meaningless.
  const auto e = errors("links:\n  - {mass: 1, inertia: 0, com_ratio: zero, rest_length: 1}\n");
  REQUIRE(e.size() == 1);
  CHECK(e[0].find("links[0].com_ratio: expected a number") != std::string::npos);
}

TEST_CASE("parents: unknown, later, self") {
  CHECK(errors("links:\n  - {name: a, mass: 1, inertia: 0, com_ratio: 0.5, rest_length: 1, parent: b}\n"
               "  - {name: b, mass: 1, inertia: 0, com_ratio: 0.5, rest_length: 1}\n")[0] ==
        "test.yaml:2:76: links[0].parent: must be the base or an earlier link, found link 2 'b'");
  CHECK(errors("links:\n  - {name: a, mass: 1, inertia: 0, com_ratio: 0.5, rest_length: 1, parent: a}\n")[0]
            .find("links[0].parent: must be the base or an earlier link") != std::string::npos);
  CHECK(errors("links:\n  - {name: a, mass: 1, inertia: 0, com_ratio: 0.5, rest_length: 1, parent: 0}\n")[0]
            .find("unknown link '0'") != std::string::npos);
}

TEST_CASE("evaluate() prints what the library computes") {
  const exosim::Config c = load(kTree);
  exosim::Diagnostics diag("test.yaml");
  const auto r = exosim::evaluate(c, diag);
  REQUIRE(r);
  CHECK(diag.empty());
  exodyn::Data d(c.model);
  CHECK(r->M == exodyn::massMatrix(c.model, d, c.q));
  CHECK(r->coriolis == exodyn::coriolis(c.model, d, c.q, c.qd));
  CHECK(r->gravity == exodyn::gravity(c.model, d, c.q));
  CHECK(r->elastic == exodyn::elastic(c.model, d, c.q));
  CHECK(r->damping == exodyn::damping(c.model, d, c.qd));
  CHECK(r->qdd == exodyn::forwardDynamics(c.model, d, c.q, c.qd, c.Q));
  CHECK(r->kinetic_energy == exodyn::kineticEnergy(c.model, d, c.q, c.qd));
  CHECK(r->potential_energy == exodyn::potentialEnergy(c.model, d, c.q));
  CHECK(r->q == c.q);
  CHECK(r->Q == c.Q);
  const Eigen::VectorXd residual = r->M * r->qdd + r->coriolis + r->gravity + r->elastic + r->damping - r->Q;
  CHECK(residual.norm() <= 1e-9 * (1 + r->Q.norm()));

  const std::string json = exosim::evalJson(*r);
  CHECK(json.rfind("{\n  \"n\": 3,\n  \"coordinates\": [\"phi_1\",", 0) == 0);
  CHECK(json.back() == '\n');
}

TEST_CASE("evaluate() refuses a vertical link, pointing at its psi") {
  const exosim::Config c = load(
      "links:\n  - {mass: 1, inertia: 0.1, com_ratio: 0.5, rest_length: 1, initial: {psi: -1.5707963267948966}}\n");
  exosim::Diagnostics diag("test.yaml");
  CHECK_FALSE(exosim::evaluate(c, diag));
  REQUIRE(diag.size() == 1);
  CHECK(diag.lines()[0].rfind("test.yaml:2:76: links[0].initial.psi: psi = -1.5707963267948966 puts link 1 'link1' vertical", 0) == 0);
}

TEST_CASE("readTextFile names the file and the system's reason") {
  std::string text, error;
  CHECK_FALSE(exosim::readTextFile("/nonexistent/x.yaml", &text, &error));
  CHECK(error == "cannot read '/nonexistent/x.yaml': No such file or directory");
}

// ---- issue 3: signals, length modes, the simulation block, tables, output files --------

TEST_CASE("signals: a number, a sine, a PD motor; prescribed lengths take delta(0)") {
  const exosim::Config c = load(R"(gravity: [-9.81, 0, 0]
links:
  - name: thigh
    mass: 7.5
    inertia: 0.145
    com_ratio: 0.433
    rest_length: 0.43
    stiffness: 1.0e5
    initial: {phi: 3.0, phi_rate: 0.5}
    force:
      phi: {pd: {kp: 400, kd: 40, reference: {sine: {offset: 3.14, amplitude: 0.35, omega: 5, phase: 0.5}}}}
      psi: {pd: {kp: 10, reference: 0.1}}
      axial: {sine: {amplitude: 20, omega: 30}}
  - name: shank
    mass: 3.49
    inertia: 0.059
    com_ratio: 0.433
    rest_length: 0.43
    length: {mode: prescribed, delta: {sine: {offset: 0.001, amplitude: 0.01, omega: 5, phase: -0.6}}}
    force: {phi: 2.5}
simulation: {t_end: 4, method: adams, atol: [1, 2, 3, 4, 5, 6, 7, 8, 9, 10]}
)");
  const exodyn::Model& m = c.model;
  const exodyn::LinkInputs& a = c.inputs[0];
  CHECK(a.torque_phi.kind == exodyn::Torque::Kind::PD);
  CHECK(a.torque_phi.kp == 400.0);
  CHECK(a.torque_phi.kd == 40.0);
  CHECK(a.torque_phi.signal.kind == exodyn::Signal::Kind::Sine);
  CHECK(a.torque_phi.signal.offset == 3.14);
  CHECK(a.torque_phi.signal.amplitude == 0.35);
  CHECK(a.torque_phi.signal.omega == 5.0);
  CHECK(a.torque_phi.signal.phase == 0.5);
  CHECK(a.torque_psi.kind == exodyn::Torque::Kind::PD);
  CHECK(a.torque_psi.kd == 0.0);  // the default
  CHECK(a.torque_psi.signal.offset == 0.1);
  CHECK(a.axial_force.kind == exodyn::Signal::Kind::Sine);
  CHECK(a.axial_force.offset == 0.0);
  CHECK(a.axial_force.phase == 0.0);
  CHECK(a.length_mode == exodyn::LengthMode::Elastic);
  // Q at t = 0 at the initial state: the PD law, the sine's value.
  CHECK(c.Q[m.idxPhi(0)] == a.torque_phi.value(0.0, 3.0, 0.5));
  CHECK(c.Q[m.idxPsi(0)] == 10.0 * 0.1);
  CHECK(c.Q[m.idxLength(0)] == 0.0);
  const exodyn::LinkInputs& b = c.inputs[1];
  CHECK(b.length_mode == exodyn::LengthMode::Prescribed);
  CHECK(b.delta_length.kind == exodyn::Signal::Kind::Sine);
  CHECK(c.q[m.idxLength(1)] == 0.43 + (0.001 + 0.01 * std::sin(-0.6)));
  CHECK(c.qd[m.idxLength(1)] == 0.01 * 5 * std::cos(-0.6));
  CHECK(b.torque_phi.signal.offset == 2.5);
  // The simulation block; the state names follow docs/simulation.md 1.
  CHECK(c.simulation_given);
  CHECK(c.has_t_end);
  CHECK(c.simulation.t_end == 4.0);
  CHECK(c.simulation.dt_out == 0.01);
  CHECK(c.simulation.method == exodyn::sim::SimulationOptions::Method::Adams);
  CHECK(c.simulation.atol_vector.size() == 10);
  CHECK(c.stateNames() == std::vector<std::string>{"phi_1", "phi_2", "psi_1", "psi_2", "l_1", "dphi_1",
                                                   "dphi_2", "dpsi_1", "dpsi_2", "dl_1"});
}

TEST_CASE("simulation defaults are those of docs/config.md, and of exodyn::sim::SimulationOptions") {
  const exosim::Config c = load("links:\n  - {mass: 1, inertia: 0.1, com_ratio: 0.5, rest_length: 1}\n");
  const exodyn::sim::SimulationOptions& s = c.simulation;
  CHECK_FALSE(c.simulation_given);
  CHECK_FALSE(c.has_t_end);
  CHECK(s.dt_out == 0.01);
  CHECK(s.method == exodyn::sim::SimulationOptions::Method::BDF);
  CHECK(s.rtol == 1e-8);
  CHECK(s.atol == 1e-10);
  CHECK(s.atol_vector.empty());
  CHECK(s.max_step == 0.0);
  CHECK(s.max_steps == 10000000);
  CHECK(s.cos_psi_margin == 1e-3);
  CHECK(s.length_margin == 0.01);
}

TEST_CASE("table CSV: header, comments, blank lines, CRLF, a byte order mark") {
  exosim::CsvRows rows;
  const auto e = exosim::parseTableCsv("\xEF\xBB\xBFtime [s], force [N]\r\n# a comment\r\n\r\n0, 1  # trailing\r\n"
                                       " 0.5 ,\t-2.5e1\r\n1,1\r\n",
                                       true, &rows);
  CHECK(e.empty());
  CHECK(rows.t == std::vector<double>{0.0, 0.5, 1.0});
  CHECK(rows.v == std::vector<double>{1.0, -25.0, 1.0});
  CHECK(rows.t_mark[1].line == 5);
  CHECK(rows.t_mark[1].column == 2);
  CHECK(rows.v_mark[1].column == 8);  // after the tab
}

TEST_CASE("table CSV: every error, located by line and column") {
  exosim::CsvRows rows;
  auto msgs = [](const std::vector<exosim::CsvError>& e) {
    std::vector<std::string> out;
    for (const auto& x : e) out.push_back(std::to_string(x.mark.line) + ":" + std::to_string(x.mark.column) + " " + x.message);
    return out;
  };
  CHECK(msgs(exosim::parseTableCsv("t,v\n0,1\n1,x\n2,3,4\n3,inf\n2,5\n", false, &rows)) ==
        std::vector<std::string>{"3:3 column 2 (value): expected a number, found 'x'",
                                 "4:5 expected 2 columns (time [s], value) separated by a comma, found 3",
                                 "5:3 column 2 (value): must be a finite number, found inf"});
  CHECK(msgs(exosim::parseTableCsv("0,1\n1,2\n1,3\n", false, &rows)) ==
        std::vector<std::string>{"3:1 times must increase strictly: 1 s follows 1 s (line 2)"});
  CHECK(msgs(exosim::parseTableCsv("", false, &rows)) ==
        std::vector<std::string>{"1:1 a table needs at least 2 rows (time [s], value), found 0"});
  CHECK(msgs(exosim::parseTableCsv("0,1\n1,2\n", true, &rows)) ==
        std::vector<std::string>{"2:3 a periodic table must end on its first value 1 (line 1), found 2"});
  // Too many errors: the first kMaxCsvErrors, then a count.
  std::string many;
  for (int k = 0; k < 30; ++k) many += "x,y\n";
  many = "0,0\n" + many;
  const auto e = exosim::parseTableCsv(many, false, &rows);
  REQUIRE(e.size() == exosim::kMaxCsvErrors + 1);
  CHECK(e.back().message == "and 40 more errors in this file (not shown)");
}

TEST_CASE("makeTable builds the library's table and locates what it rejects") {
  std::vector<exosim::CsvError> errors;
  const auto t = exosim::makeTable("0,0\n1,2\n2,0\n", exodyn::Table::Interpolation::Cubic, true, &errors);
  REQUIRE(t);
  CHECK(errors.empty());
  CHECK(t->periodic());
  CHECK(t->interpolation() == exodyn::Table::Interpolation::Cubic);
  CHECK(t->values() == std::vector<double>{0.0, 2.0, 0.0});
}

TEST_CASE("messages about a table file are sorted at the config line that names it") {
  exosim::Diagnostics d("c.yaml");
  d.error({9, 3}, "b", "later in the config");
  d.errorIn("t.csv", {2, 1}, {5, 7}, KeyPath().key("a"), "second line of the table");
  d.errorIn("t.csv", {1, 4}, {5, 7}, KeyPath().key("a"), "first line of the table");
  d.error({5, 1}, "c", "earlier in the config");
  CHECK(d.lines() == std::vector<std::string>{"c.yaml:5:1: c: earlier in the config",
                                              "t.csv:1:4: a: first line of the table",
                                              "t.csv:2:1: a: second line of the table",
                                              "c.yaml:9:3: b: later in the config"});
}

TEST_CASE("tables are read relative to the config's directory") {
  char dir_template[] = "/tmp/exosim_core_test.XXXXXX";
  REQUIRE(::mkdtemp(dir_template));
  const std::string dir = dir_template;
  { std::ofstream(dir + "/f.csv") << "t,F\n0,1\n1,3\n"; }
  const std::string text =
      "links:\n  - {mass: 1, inertia: 0.1, com_ratio: 0.5, rest_length: 1,\n"
      "     force: {axial: {table: {file: f.csv}}}}\n";
  exosim::LoadResult r = exosim::loadConfig(text, dir + "/c.yaml");
  REQUIRE(r.ok());
  const exodyn::Signal& s = r.config->inputs[0].axial_force;
  REQUIRE(s.kind == exodyn::Signal::Kind::Table);
  CHECK(s.table->interpolation() == exodyn::Table::Interpolation::Linear);  // the default
  CHECK(s.value(0.5) == 2.0);
  CHECK(r.config->Q[2] == 1.0);
  // From elsewhere, the same name is not found, and the error names the path tried.
  exosim::LoadOptions in_missing_dir;
  in_missing_dir.base_dir = "/nonexistent-dir";
  exosim::LoadResult bad = exosim::loadConfig(text, "c.yaml", in_missing_dir);
  REQUIRE_FALSE(bad.ok());
  CHECK(bad.diagnostics.lines()[0] ==
        "c.yaml:3:36: links[0].force.axial.table.file: cannot read '/nonexistent-dir/f.csv': No such file or directory");
  std::remove((dir + "/f.csv").c_str());
  ::rmdir(dir.c_str());
}

TEST_CASE("OutputFile: the target appears only on commit; abandon leaves nothing") {
  char dir_template[] = "/tmp/exosim_core_test.XXXXXX";
  REQUIRE(::mkdtemp(dir_template));
  const std::string dir = dir_template, path = dir + "/out.csv";
  auto exists = [](const std::string& p) { return ::access(p.c_str(), F_OK) == 0; };
  std::string error;
  {
    exosim::OutputFile f;
    REQUIRE(f.open(path, &error));
    CHECK(exists(f.tempPath()));
    CHECK(f.write("a,b\n"));
    CHECK_FALSE(exists(path));
    const std::string temp = f.tempPath();
    REQUIRE(f.commit(&error));
    CHECK_FALSE(exists(temp));
  }
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  CHECK(ss.str() == "a,b\n");
  std::string temp;
  {
    exosim::OutputFile f;
    REQUIRE(f.open(path, &error));
    f.write("partial");
    temp = f.tempPath();
  }  // destroyed without commit
  CHECK_FALSE(exists(temp));
  std::ifstream again(path);
  std::stringstream ss2;
  ss2 << again.rdbuf();
  CHECK(ss2.str() == "a,b\n");  // untouched
  exosim::OutputFile g;
  CHECK_FALSE(g.open(dir + "/missing/x.csv", &error));
  CHECK(error == "cannot write '" + dir + "/missing/x.csv': No such file or directory");
  std::remove(path.c_str());
  ::rmdir(dir.c_str());
}

TEST_CASE("OutputFile: a no-replace commit never replaces a file, even one that appeared meanwhile") {
  char dir_template[] = "/tmp/exosim_core_test.XXXXXX";
  REQUIRE(::mkdtemp(dir_template));
  const std::string dir = dir_template, path = dir + "/new.yaml";
  auto exists = [](const std::string& p) { return ::access(p.c_str(), F_OK) == 0; };
  auto read = [](const std::string& p) {
    std::ifstream in(p);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
  };
  std::string error;
  {
    exosim::OutputFile f;  // no file yet: placed
    REQUIRE(f.open(path, &error));
    f.write("first\n");
    const std::string temp = f.tempPath();
    REQUIRE(f.commit(&error, false));
    CHECK_FALSE(exists(temp));
  }
  CHECK(read(path) == "first\n");
  {
    exosim::OutputFile f;  // the file exists when committing: refused, nothing left
    REQUIRE(f.open(path, &error));
    f.write("second\n");
    const std::string temp = f.tempPath();
    CHECK_FALSE(f.commit(&error, false));
    CHECK(error == "cannot write '" + path + "': File exists");
    CHECK_FALSE(exists(temp));
  }
  CHECK(read(path) == "first\n");
  std::remove(path.c_str());
  ::rmdir(dir.c_str());
}

TEST_CASE("simulation: the output sample count must stay representable") {
  const auto e = errors("links:\n  - {mass: 1, inertia: 0.1, com_ratio: 0.5, rest_length: 1}\n"
                        "simulation: {t_end: 1e300, dt_out: 1e-300}\n");
  REQUIRE(e.size() == 1);
  CHECK(e[0] == "test.yaml:3:36: simulation.dt_out: t_end / dt_out = inf output samples, more than 1e15");
}
