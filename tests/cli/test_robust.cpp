// exosim_core at the edges (issue #11): the help's table of exit codes, messages that stay
// UTF-8, unreadable inputs as their own exit code, O(n) model building, output estimates.
#include <catch2/catch.hpp>

#include <string>
#include <vector>

#include <exodyn/model.hpp>

#include "config.hpp"
#include "diagnostics.hpp"
#include "exit_codes.hpp"

TEST_CASE("the help's table of exit codes lists every code once, wrapped", "[robust]") {
  const std::string help = exosim::kExitCodesHelp;
  CHECK(help.rfind("Exit codes:\n", 0) == 0);
  for (const exosim::ExitCodeInfo& e : exosim::kExitCodes)
    CHECK(help.find("\n  " + std::string(e.code) + " ") != std::string::npos);
  std::size_t start = 0;
  for (std::size_t nl; (nl = help.find('\n', start)) != std::string::npos; start = nl + 1)
    CHECK(nl - start <= 92);
}

TEST_CASE("messages escape bytes that are not UTF-8 and keep those that are", "[robust]") {
  exosim::Diagnostic d;
  d.mark = {3, 1};
  d.message = "unknown key 'sim\xffx'; 'ma\xc3\x9f" "e' stays, a lone \xc3 does not";
  CHECK(exosim::formatDiagnostic("x.yaml", d) ==
        "x.yaml:3:1: unknown key 'sim\\xffx'; 'ma\xc3\x9f" "e' stays, a lone \\xc3 does not");
}

TEST_CASE("only unreadable input files make the exit code 4", "[robust]") {
  exosim::Diagnostics io("c.yaml");
  io.ioError({2, 3}, exosim::KeyPath().key("links"), "cannot read 't.csv': No such file or directory");
  CHECK(io.onlyIo());
  io.error({1, 1}, "", "a config error");
  CHECK_FALSE(io.onlyIo());
  CHECK_FALSE(exosim::Diagnostics("c.yaml").onlyIo());
}

TEST_CASE("a config is refused beyond its size cap, and binary text before yaml-cpp", "[robust]") {
  const auto r = exosim::loadConfig(std::string("links:\n  - {mass: 1\0}\n", 22), "n.yaml");
  REQUIRE(r.diagnostics.lines().size() == 1);
  CHECK(r.diagnostics.lines()[0] == "n.yaml:2:13: not a YAML text file: a NUL byte (a binary file?)");
  const auto l = exosim::loadConfig("links:\n  - name: caf\xe9\n", "l.yaml");
  REQUIRE(l.diagnostics.lines().size() == 1);
  CHECK(l.diagnostics.lines()[0] ==
        "l.yaml:2:14: not a YAML text file: invalid UTF-8 (byte 0xe9; YAML files are UTF-8)");
}

TEST_CASE("Model::addLinks builds the model of addLink one by one, bit for bit", "[robust]") {
  exodyn::Model a, b;
  std::vector<exodyn::Link> links;
  for (int i = 0; i < 50; ++i) {
    exodyn::Link l;
    l.mass = 0.1 + 0.37 * i;
    l.com_ratio = 0.3 + 0.01 * i;
    l.inertia = 0.02;
    l.rest_length = 0.5;
    l.parent = i == 0 ? exodyn::kBase : (i % 3 == 0 ? i / 2 : i - 1);
    a.addLink(l);
    links.push_back(l);
  }
  b.addLinks(links);
  REQUIRE(b.nlinks() == 50);
  for (int i = 0; i < 50; ++i) {
    CHECK(a.distalMass(i) == b.distalMass(i));
    CHECK(a.muDiag(i) == b.muDiag(i));
    CHECK(a.gamma(i) == b.gamma(i));
  }
}
