// Unit tests of ParsedConfig (config.hpp): a config parsed once and loaded many times, each
// with its own --set overrides (exosim sweep, docs/sweep.md "Performance"), gives exactly
// what loadConfig of the text gives — the same config and the same located messages (the
// copied tree keeps every mark) —, one load never changes another, and loads may run on
// several threads at once.
#include <catch2/catch.hpp>

#include <yaml-cpp/yaml.h>

#include <map>
#include <string>
#include <thread>
#include <vector>

#include "config.hpp"
#include "config_args.hpp"
#include "yaml_merge.hpp"

namespace {

// Anchors, an alias and a merge key: the tree that --set unshares.
const char* const kText = R"(definitions:
  leg: &leg
    mass: 4.0
    inertia: 0.05
    com_ratio: 0.45
    rest_length: 0.8
    initial: {psi: -1.0, phi: 0.5}
links:
  - name: thigh
    <<: *leg
    stiffness: &k 2.0e4
  - name: shank
    <<: *leg
    mass: 3.0
    stiffness: *k
    damping: 5
simulation: {t_end: 1.0}
)";

/// A tree as text with its sharing: each node by type, text and mark, a node reached again
/// as "#k" (k its first visit); `ids` collects the nodes (their identity: YAML::Node::is).
struct Shape {
  std::vector<YAML::Node> seen;
  std::string of(const YAML::Node& n) {
    for (std::size_t k = 0; k < seen.size(); ++k)
      if (seen[k].is(n)) return "#" + std::to_string(k);
    seen.push_back(n);
    const std::string at = "@" + std::to_string(n.Mark().line) + ":" + std::to_string(n.Mark().column);
    if (n.IsScalar()) return n.Scalar() + at;
    std::string out = (n.IsMap() ? "{" : "[") + at;
    for (auto it = n.begin(); it != n.end(); ++it)
      out += n.IsMap() ? " " + of(it->first) + ": " + of(it->second) : " " + of(*it);
    return out + (n.IsMap() ? "}" : "]");
  }
};

std::string lines(const exosim::LoadResult& r) {
  std::string out;
  for (const std::string& l : r.diagnostics.lines()) out += l + "\n";
  return out;
}

exosim::LoadOptions with(std::vector<std::string> sets) {
  exosim::LoadOptions o;
  o.overrides = std::move(sets);
  return o;
}

/// Both ways of loading, compared: the same messages, and the same effective config.
void same(const exosim::ParsedConfig& parsed, const std::string& text, const std::vector<std::string>& sets) {
  const exosim::LoadResult a = exosim::loadConfig(parsed, with(sets));
  const exosim::LoadResult b = exosim::loadConfig(text, "p.yaml", with(sets));
  CAPTURE(sets);
  REQUIRE(a.ok() == b.ok());
  CHECK(lines(a) == lines(b));
  if (a.ok()) CHECK(exosim::effectiveConfigYaml(*a.config) == exosim::effectiveConfigYaml(*b.config));
}

}  // namespace

TEST_CASE("a parsed config loads as its text does, with and without overrides", "[parsed]") {
  const exosim::ParsedConfig parsed(kText, "p.yaml");
  same(parsed, kText, {});
  same(parsed, kText, {"links[0].mass=2.5"});
  same(parsed, kText, {"links[1].stiffness=3.0e4", "simulation.t_end=2"});
  // Refused values and paths: the same located messages (in the file and in the --set).
  same(parsed, kText, {"links[0].mass=-1"});
  same(parsed, kText, {"links[1].damping=[1, 2]", "links[0].mas=3"});
  same(parsed, kText, {"links[3].mass=1"});
  same(parsed, kText, {"links[0].initial.psi=abc"});
  // A file with errors of its own, with and without overrides.
  const std::string bad = std::string(kText) + "links2: 1\n";
  const exosim::ParsedConfig parsed_bad(bad, "p.yaml");
  same(parsed_bad, bad, {});
  same(parsed_bad, bad, {"links[0].mass=2"});
  const std::string syntax = "links: [\n";
  same(exosim::ParsedConfig(syntax, "p.yaml"), syntax, {"links[0].mass=2"});
}

TEST_CASE("deepCopy with the tree's shared nodes found once copies as deepCopy does", "[parsed]") {
  // x reached twice (an alias), y a cycle (an alias inside its own anchor), z once.
  const YAML::Node doc = YAML::Load("a: &x {p: 1, q: [2, 3]}\nb: *x\nc: &y [4, *y]\nz: {r: 5}\n");
  const exosim::SharedNodes shared = exosim::sharedNodes(doc);
  CHECK(shared.ids.size() == 2);
  const YAML::Node plain = exosim::deepCopy(doc), fast = exosim::deepCopy(doc, shared);
  const std::string want = Shape().of(doc);
  INFO(want);
  CHECK(want.find("b@1:0: #") != std::string::npos);  // the shape shows the sharing
  CHECK(Shape().of(plain) == want);
  CHECK(Shape().of(fast) == want);
  // The copy shares no node with the original.
  Shape a, b;
  a.of(doc);
  b.of(fast);
  for (const YAML::Node& n : a.seen)
    for (const YAML::Node& m : b.seen) CHECK_FALSE(n.is(m));
  // A tree without sharing: none found.
  CHECK(exosim::sharedNodes(YAML::Load("links: [{mass: 1, k: [1, 1]}, {mass: 1}]")).ids.empty());
  CHECK(exosim::sharedNodes(YAML::Load(kText)).ids.size() == 2);  // *leg (twice) and *k
}

TEST_CASE("one load's overrides do not reach the next", "[parsed]") {
  const exosim::ParsedConfig parsed(kText, "p.yaml");
  for (const char* m : {"1.5", "7", "2.25"}) {
    const exosim::LoadResult r = exosim::loadConfig(parsed, with({std::string("links[0].mass=") + m}));
    REQUIRE(r.ok());
    CHECK(r.config->model.link(0).mass == Approx(std::stod(m)));
    CHECK(r.config->model.link(1).mass == 3.0);  // merged from the same anchor: not shared
  }
  const exosim::LoadResult base = exosim::loadConfig(parsed);
  REQUIRE(base.ok());
  CHECK(base.config->model.link(0).mass == 4.0);
  CHECK(base.config->model.link(1).stiffness == 2.0e4);
}

TEST_CASE("loads of one parsed config on two threads at once", "[parsed]") {
  const exosim::ParsedConfig parsed(kText, "p.yaml");
  std::vector<double> got[2];
  auto work = [&](int t) {
    for (int k = 0; k < 50; ++k) {
      const double m = 1.0 + k + 100.0 * t;
      const exosim::LoadResult r = exosim::loadConfig(parsed, with({"links[0].mass=" + std::to_string(m)}));
      got[t].push_back(r.ok() ? r.config->model.link(0).mass : -1.0);
    }
  };
  std::thread other(work, 1);
  work(0);
  other.join();
  for (int t = 0; t < 2; ++t)
    for (int k = 0; k < 50; ++k) CHECK(got[t][static_cast<std::size_t>(k)] == 1.0 + k + 100.0 * t);
}
