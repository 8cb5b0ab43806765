// exosim — the `simulation:` block of a config: exosim run's settings, read into an
// exodyn::sim::SimulationOptions and checked (docs/config.md, "The simulation block").
#include <cmath>
#include <limits>
#include <vector>

#include "json.hpp"
#include "loader.hpp"

namespace exosim {

namespace {

using Method = exodyn::sim::SimulationOptions::Method;

void readAtol(ReadContext& ctx, const MapReader& m, exodyn::sim::SimulationOptions& sim, AtolList* atol) {
  const YAML::Node& node = m.value("atol");
  const KeyPath path = m.path("atol");
  auto positive = [&](const YAML::Node& e, const KeyPath& p, SourceMark mk) -> std::optional<double> {
    const auto v = readFiniteNumber(ctx, e, p, mk, "");
    if (!v) return std::nullopt;
    if (!(*v > 0)) {
      ctx.diag.error(mk, p, "must be > 0, found " + e.Scalar());
      return std::nullopt;
    }
    return v;
  };
  if (node.IsSequence()) {
    atol->given = true;
    atol->mark = m.valueMark("atol");
    atol->count = node.size();
    bool ok = true;
    std::vector<double> values;
    for (std::size_t k = 0; k < node.size(); ++k) {
      const YAML::Node e = node[k];
      const SourceMark mk = e.IsNull() ? m.valueMark("atol") : markOf(e);
      ctx.marks.set(path.index(k), mk);
      const auto v = positive(e, path.index(k), mk);
      if (v)
        values.push_back(*v);
      else
        ok = false;
    }
    if (ok) sim.atol_vector = values;
    return;
  }
  if (isPlainScalar(node)) {
    double x = 0;
    if (parseNumber(node.Scalar(), &x) != NumberParse::NotANumber) {
      if (const auto v = positive(node, path, m.valueMark("atol"))) sim.atol = *v;
      return;
    }
  }
  ctx.diag.error(m.valueMark("atol"), path,
                  "expected a number or a list with one number per state component, found " +
                      describe(node));
}

}  // namespace

void readSimulationBlock(ReadContext& ctx, const MapReader& root, Config& cfg, AtolList* atol) {
  MapReader m(ctx, root.value("simulation"), root.path("simulation"), simulationKeys(),
              "a map of simulation settings (t_end, dt_out, method, rtol, atol, ...)",
              root.valueMark("simulation"));
  if (!m.ok()) return;
  exodyn::sim::SimulationOptions& sim = cfg.simulation;
  cfg.simulation_given = true;
  // (key, where, lower bound, bound included, upper bound (exclusive) or none)
  struct Bounded {
    const char* key;
    double* into;
    double lo;
    bool lo_included;
    double hi;  // excluded; +inf for none
  };
  const double inf = std::numeric_limits<double>::infinity();
  const Bounded numbers[] = {
      {"t_end", &sim.t_end, 0.0, false, inf},
      {"dt_out", &sim.dt_out, 0.0, false, inf},
      {"rtol", &sim.rtol, 0.0, false, inf},
      {"max_step", &sim.max_step, 0.0, true, inf},
      {"cos_psi_margin", &sim.cos_psi_margin, 0.0, true, 1.0},
      {"length_margin", &sim.length_margin, 0.0, true, 1.0},
  };
  for (const Bounded& b : numbers) {
    if (!m.has(b.key)) continue;
    const auto v = readFiniteNumber(ctx, m, b.key, m.spec(b.key).unit);
    if (!v) continue;
    const bool lo_ok = b.lo_included ? *v >= b.lo : *v > b.lo;
    if (!lo_ok || !(*v < b.hi)) {
      std::string range = std::string(b.lo_included ? ">= " : "> ") + shortestDecimal(b.lo);
      if (b.hi < inf) range = "in [" + shortestDecimal(b.lo) + ", " + shortestDecimal(b.hi) + ")";
      const std::string unit = m.spec(b.key).unit;
      ctx.diag.error(m.valueMark(b.key), m.path(b.key),
                      "must be " + range + (unit.empty() ? "" : " " + unit) + ", found " +
                          m.value(b.key).Scalar());
      continue;
    }
    *b.into = *v;
    if (std::string(b.key) == "t_end") cfg.has_t_end = true;
  }
  // The sample count t_end/dt_out must stay an exact integer of a double (and of a long).
  if (cfg.has_t_end && !(sim.t_end / sim.dt_out <= 1e15)) {
    const std::string key = m.has("dt_out") ? "dt_out" : "t_end";
    ctx.diag.error(m.valueMark(key), m.path(key),
                    "t_end / dt_out = " + rounded(sim.t_end / sim.dt_out) +
                        " output samples, more than 1e15");
  }
  if (m.has("method")) {
    const auto c = readChoice(ctx, m.value("method"), m.path("method"), m.valueMark("method"),
                              {"bdf", "adams"});
    if (c) sim.method = *c == "adams" ? Method::Adams : Method::BDF;
  }
  if (m.has("max_steps")) {
    const auto v = readFiniteNumber(ctx, m, "max_steps", "");
    if (v) {
      if (!(*v >= 1) || *v != std::floor(*v) || *v > 9.0e18) {
        ctx.diag.error(m.valueMark("max_steps"), m.path("max_steps"),
                        "must be a whole number >= 1, found " + m.value("max_steps").Scalar());
      } else {
        sim.max_steps = static_cast<long>(*v);
      }
    }
  }
  if (m.has("atol")) readAtol(ctx, m, sim, atol);
}

void checkAtolSize(ReadContext& ctx, Config& cfg, const AtolList& atol) {
  if (!atol.given) return;
  const std::vector<std::string> names = cfg.stateNames();
  if (names.size() == atol.count) return;
  std::string list;
  for (std::size_t k = 0; k < names.size(); ++k) list += (k ? ", " : "") + names[k];
  ctx.diag.error(atol.mark, KeyPath().key("simulation").key("atol"),
                  "expected " + std::to_string(names.size()) +
                      " entries, one per state component (" + list + "), found " +
                      std::to_string(atol.count));
  cfg.simulation.atol_vector.clear();
}

}  // namespace exosim
