// exosim — the `simulation:` block of a config: exosim run's settings, read into an
// exodyn::sim::SimulationOptions and checked (docs/config.md, "The simulation block").
#include <cmath>
#include <iostream>
#include <vector>

#include "json.hpp"
#include "loader.hpp"

namespace exosim {

namespace {

using Method = exodyn::sim::SimulationOptions::Method;

void readAtol(ReadContext& ctx, const MapReader& m, exodyn::sim::SimulationOptions& sim, AtolList* atol) {
  const YAML::Node& node = m.value("atol");
  const KeyPath path = m.path("atol");
  const exodyn::sim::OptionBound& bound = *exodyn::sim::optionBound("atol");
  auto positive = [&](const YAML::Node& e, const KeyPath& p, SourceMark mk) -> std::optional<double> {
    const auto v = readFiniteNumber(ctx, e, p, mk, "");
    if (!v) return std::nullopt;
    if (!bound.admits(*v, sim)) {
      ctx.diag.error(mk, p, bound.requirement(sim) + ", found " + e.Scalar());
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
  // The ranges are exodyn's (exodyn::sim::optionBounds, also checked by the Simulator);
  // atol, a number or a list, is read below.
  for (const exodyn::sim::OptionBound& b : exodyn::sim::optionBounds()) {
    if (std::string(b.key) == "atol" || !m.has(b.key)) continue;
    const auto v = readFiniteNumber(ctx, m, b.key, m.spec(b.key).unit);
    if (!v) continue;
    if (!b.admits(*v, sim)) {
      ctx.diag.error(m.valueMark(b.key), m.path(b.key),
                     b.requirement(sim) + ", found " + m.value(b.key).Scalar());
      continue;
    }
    sim.*b.member = *v;
    if (std::string(b.key) == "t_end") cfg.has_t_end = true;
  }
  // The sample count t_end/dt_out must stay an exact integer of a double (and of a long).
  if (cfg.has_t_end && !(sim.t_end / sim.dt_out <= exodyn::sim::kMaxOutputSamples)) {
    const std::string key = m.has("dt_out") ? "dt_out" : "t_end";
    ctx.diag.error(m.valueMark(key), m.path(key),
                    "t_end / dt_out = " + rounded(sim.t_end / sim.dt_out) +
                        " output samples, more than 1e15");
  }
  if (m.has("method")) {
    const auto c = readChoice(ctx, m.value("method"), m.path("method"), m.valueMark("method"),
                              {"bdf", "adams", "erk", "auto"});
    if (c) exodyn::sim::integrationMethodFromName(*c, &sim.method);
  }
  if (m.has("linear_solver")) {
    const auto c = readChoice(ctx, m.value("linear_solver"), m.path("linear_solver"), m.valueMark("linear_solver"),
                              {"dense", "krylov", "auto"});
    if (c) exodyn::sim::linearSolverFromName(*c, &sim.linear_solver);
  }
  if (m.has("order")) {
    const auto v = readFiniteNumber(ctx, m, "order", "");
    if (v) {
      if (*v != std::floor(*v) || std::abs(*v) > 100 || !exodyn::sim::erkOrderValid(static_cast<int>(*v)))
        ctx.diag.error(m.valueMark("order"), m.path("order"),
                       "must be 5 or 8 (the orders of method erk), found " + m.value("order").Scalar());
      else
        sim.order = static_cast<int>(*v);
    }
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

bool checkRunSettings(const Config& cfg, std::ostream& err) {
  if (cfg.has_t_end) return true;
  Diagnostics diag(cfg.source);
  const KeyPath sim = KeyPath().key("simulation");
  if (cfg.simulation_given)
    diag.error(cfg.marks.find(sim), sim.key("t_end"),
               "missing required key 't_end' (the end time [s], which exosim run needs)");
  else
    diag.error(SourceMark{1, 1}, sim,
               "exosim run needs a 'simulation' block with at least t_end, the end time [s] "
               "(docs/config.md)");
  diag.print(err);
  return false;
}

}  // namespace exosim
