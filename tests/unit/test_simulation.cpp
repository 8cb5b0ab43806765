// The CVODE simulator (issue 3): invariants, energy balance, parametric resonance,
// singularities and failures. The reference-trajectory comparison is in
// test_sim_trajectories.cpp.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <csignal>
#include <random>
#include <limits>

#include "exodyn/sim/simulator.hpp"
#include "test_support.hpp"

using exodyn::LengthMode;
using exotest::closeRel;
using exodyn::Signal;
using exodyn::sim::SimulationOptions;
using exodyn::sim::SimulationStatus;
using exodyn::Torque;

namespace {

exodyn::Model undamped(std::vector<int> parents, unsigned seed, double k = 2e3) {
  auto m = exotest::makeModel(parents, seed);
  for (int i = 0; i < m.nlinks(); ++i) {
    auto L = m.link(i);
    L.damping = 0.0;
    L.stiffness = k;
    m.setLink(i, L);
  }
  return m;
}

/// A moderate initial state (|ψ| ≤ 0.6) away from the chart's poles.
exotest::State gentle(const exodyn::Model& m, unsigned seed) {
  auto s = exotest::randomState(m, seed);
  for (int i = 0; i < m.nlinks(); ++i) {
    s.q[m.idxPsi(i)] *= 0.5;
    s.q[m.idxLength(i)] = m.link(i).rest_length * (1.0 + 0.002 * (i % 2 ? 1 : -1));
  }
  s.qd *= 0.5;
  return s;
}

/// Angular momentum about the unit axis a: a · Σ (m_i c_i × ċ_i + I_i e_i × ė_i), with e_i
/// the link's direction (cos ψ cos φ, cos ψ sin φ, sin ψ) — a slender rod has no inertia
/// about its own axis (docs/model.md §1). From positions and the angles, not from M.
double angularMomentumAbout(const Eigen::Vector3d& a, const exodyn::Model& m, exodyn::Data& d,
                            const Eigen::VectorXd& q, const Eigen::VectorXd& qd) {
  exodyn::forwardKinematics(m, d, q, qd);
  double L = 0.0;
  for (int i = 0; i < m.nlinks(); ++i) {
    const double f = q[m.idxPhi(i)], p = q[m.idxPsi(i)], fd = qd[m.idxPhi(i)], pd = qd[m.idxPsi(i)];
    const Eigen::Vector3d e(std::cos(p) * std::cos(f), std::cos(p) * std::sin(f), std::sin(p));
    const Eigen::Vector3d ed(-std::sin(p) * std::cos(f) * pd - std::cos(p) * std::sin(f) * fd,
                             -std::sin(p) * std::sin(f) * pd + std::cos(p) * std::cos(f) * fd,
                             std::cos(p) * pd);
    const Eigen::Vector3d c = d.com.col(i), v = d.com_velocity.col(i);
    L += a.dot(m.link(i).mass * c.cross(v) + m.link(i).inertia * e.cross(ed));
  }
  return L;
}

}  // namespace

TEST_CASE("free undamped motion conserves energy to 1e-9 over 10 s", "[simulation][physics]") {
  // The drift is the integrator's (it scales with rtol: docs/simulation.md §6). Adams, the
  // method for undamped oscillation, keeps E to 1e-9 at rtol 1e-13; BDF, whose error
  // constants damp oscillations, to 2e-8 at the same tolerance.
  for (auto method : {SimulationOptions::Method::Adams, SimulationOptions::Method::BDF}) {
    const double bound = method == SimulationOptions::Method::Adams ? 1e-9 : 2e-8;
    const auto m = undamped({-1, 0, 1}, 11);
    const auto s = gentle(m, 11);
    SimulationOptions o;
    o.t_end = 10.0;
    o.dt_out = 0.05;
    o.method = method;
    o.rtol = 1e-13;
    o.atol = 1e-13;
    exodyn::sim::Simulator sim(m, std::vector<exodyn::LinkInputs>(3), o);
    double E0 = std::numeric_limits<double>::quiet_NaN(), worst = 0.0;
    const auto r = sim.run(s.q, s.qd, [&](const exodyn::sim::SimulationSample& x) {
      if (std::isnan(E0)) E0 = x.E;
      worst = std::max(worst, std::abs(x.E - E0));
      return true;
    });
    REQUIRE(r.ok());
    INFO("method " << int(method) << " max |E - E0| / |E0| = " << worst / std::abs(E0));
    CHECK(worst <= bound * std::abs(E0));
    CHECK(r.t_final == Approx(10.0));
    CHECK(r.work.empty());
  }
}

TEST_CASE("angular momentum about the axis of gravity is conserved without inputs",
          "[simulation][physics]") {
  // Gravity along -x: the chains hang about phi = pi, psi = 0, on the chart's equator, so
  // the run stays far from the poles (docs/simulation.md §4) and the conservation is tested
  // on the equations themselves, not through the pole guard. (With g along -z, hanging
  // links sit at the pole psi = -pi/2.)
  const Eigen::Vector3d axis(1.0, 0.0, 0.0);
  for (const auto& parents : {std::vector<int>{-1, 0, 1}, std::vector<int>{-1, 0, 0, 2}}) {
    auto m = undamped(parents, 12);
    m.setGravity(-9.81 * axis);
    exodyn::Data d(m);
    auto s = exotest::randomState(m, 12);
    for (int i = 0; i < m.nlinks(); ++i) {
      s.q[m.idxPhi(i)] = M_PI + 0.4 * s.q[m.idxPhi(i)] / 3.0;  // within 0.4 of hanging
      s.q[m.idxPsi(i)] *= 0.4;
      s.q[m.idxLength(i)] = m.link(i).rest_length * (1.0 + 0.002 * (i % 2 ? 1 : -1));
    }
    s.qd *= 0.25;
    SimulationOptions o;
    o.t_end = 5.0;
    o.dt_out = 0.1;
    o.method = SimulationOptions::Method::Adams;
    o.rtol = 1e-12;
    o.atol = 1e-12;
    exodyn::sim::Simulator sim(m, std::vector<exodyn::LinkInputs>(parents.size()), o);
    const double L0 = angularMomentumAbout(axis, m, d, s.q, s.qd);
    REQUIRE(std::abs(L0) > 1e-2);  // a case that can fail
    const double Ly0 = angularMomentumAbout(Eigen::Vector3d::UnitY(), m, d, s.q, s.qd);
    double worst = 0.0, min_cos_psi = 1.0, change_y = 0.0;
    const auto r = sim.run(s.q, s.qd, [&](const exodyn::sim::SimulationSample& x) {
      worst = std::max(worst, std::abs(angularMomentumAbout(axis, m, d, x.system.q(), x.system.qd()) - L0));
      change_y = std::max(change_y, std::abs(angularMomentumAbout(Eigen::Vector3d::UnitY(), m, d,
                                                                  x.system.q(), x.system.qd()) - Ly0));
      for (int i = 0; i < m.nlinks(); ++i)
        min_cos_psi = std::min(min_cos_psi, std::abs(std::cos(x.system.q()[m.idxPsi(i)])));
      return true;
    });
    REQUIRE(r.ok());
    INFO("L0 = " << L0 << ", max drift " << worst << ", min |cos psi| " << min_cos_psi);
    CHECK(min_cos_psi > 0.2);
    CHECK(worst <= 1e-8 * std::abs(L0));
    // A component across gravity is not conserved: the function above can tell.
    CHECK(change_y > 1e-3);
  }
}

TEST_CASE("forced and damped runs close the energy balance", "[simulation][physics]") {
  auto m = exotest::makeModel({-1, 0, 1}, 13);  // damped springs
  std::vector<exodyn::LinkInputs> in(3);
  in[0].torque_phi = Torque::open(Signal::sine(0.2, 1.5, 3.0, 0.1));
  in[0].torque_psi = Torque::pd(Signal::sine(0.3, 0.2, 2.0, 0.0), 50.0, 5.0);
  in[1].axial_force = Signal::sine(0.0, 40.0, 25.0, 0.0);
  in[2].length_mode = LengthMode::Prescribed;
  in[2].delta_length = Signal::sine(0.0, 0.01, 12.0, 0.3);
  const auto s = gentle(m, 13);
  for (double rtol : {1e-6, 1e-9}) {
    SimulationOptions o;
    o.t_end = 3.0;
    o.rtol = rtol;
    o.atol = rtol * 1e-2;
    exodyn::sim::Simulator sim(m, in, o);
    double E_scale = 0.0;
    const auto r = sim.run(s.q, s.qd, [&](const exodyn::sim::SimulationSample& x) {
      E_scale = std::max({E_scale, std::abs(x.T), std::abs(x.V), std::abs(x.work_in)});
      return true;
    });
    REQUIRE(r.ok());
    INFO("rtol " << rtol << ": residual " << r.max_energy_residual << " of scale " << E_scale
                 << ", dissipated " << r.dissipated << ", W_in " << r.work_in);
    CHECK(r.dissipated > 0.0);
    CHECK(r.max_energy_residual <= 100 * rtol * E_scale);
    REQUIRE(r.work.size() == 4);  // M_phi_1, M_psi_1, Fa_2, F_3
    CHECK(r.work[0].name == "M_phi_1");
    CHECK(r.work[3].name == "F_3");
    for (const auto& w : r.work) {
      CHECK(w.positive >= 0.0);
      CHECK(w.negative <= 0.0);
    }
  }
}

TEST_CASE("prescribed lengths follow l0 + dl(t) exactly", "[simulation]") {
  auto m = exotest::makeModel({-1, 0}, 14);
  std::vector<exodyn::LinkInputs> in(2);
  in[1].length_mode = LengthMode::Prescribed;
  in[1].delta_length = Signal::sine(0.0, 0.02, 7.0, 0.5);
  SimulationOptions o;
  o.t_end = 1.0;
  exodyn::sim::Simulator sim(m, in, o);
  CHECK(sim.system().nfree() == 5);
  const auto s = gentle(m, 14);
  int samples = 0;
  const auto r = sim.run(s.q, s.qd, [&](const exodyn::sim::SimulationSample& x) {
    const double l = m.link(1).rest_length + 0.02 * std::sin(7.0 * x.t + 0.5);
    CHECK(x.system.q()[m.idxLength(1)] == Approx(l).epsilon(1e-15));
    CHECK(x.system.qd()[m.idxLength(1)] == Approx(0.14 * std::cos(7.0 * x.t + 0.5)).margin(1e-15));
    ++samples;
    return true;
  });
  CHECK(r.ok());
  CHECK(samples == 101);
}

TEST_CASE("parametric resonance of a pendulum with a periodically changing length",
          "[simulation][physics]") {
  // A planar pendulum (φ̇ = 0) hanging along −x (gravity −x: the equator of the chart),
  // length l0 (1 + ε sin ωt). The linearized ψ equation is a Mathieu equation: the rest
  // state is unstable in a tongue around ω = 2 ω0 and stable far from it.
  const double m_ = 1.0, n = 1.0, l0 = 1.0, g = 9.81, eps = 0.1;
  exodyn::Model m;
  m.addLink(exotest::makeLink("pendulum", exodyn::kBase, m_, 0.0, n, l0));
  m.setGravity(Eigen::Vector3d(-g, 0, 0));
  const double w0 = std::sqrt(g / l0);
  auto amplitude = [&](double omega) {
    std::vector<exodyn::LinkInputs> in(1);
    in[0].length_mode = LengthMode::Prescribed;
    in[0].delta_length = Signal::sine(0.0, eps * l0, omega, 0.0);
    SimulationOptions o;
    o.t_end = 40.0 * 2 * M_PI / w0;
    o.dt_out = 0.01;
    o.rtol = 1e-9;
    o.atol = 1e-12;
    exodyn::sim::Simulator sim(m, in, o);
    Eigen::VectorXd q(3), qd(3);
    q << M_PI, 0.01, l0;
    qd.setZero();
    double first = 0.0, biggest = 0.0, planar = 0.0;
    const auto r = sim.run(q, qd, [&](const exodyn::sim::SimulationSample& x) {
      const double a = std::abs(x.system.q()[1]);
      if (x.t < 2 * M_PI / w0) first = std::max(first, a);
      biggest = std::max(biggest, a);
      planar = std::max(planar, std::abs(x.system.qd()[0]));
      return biggest < 0.3;  // stop once clearly growing, well before the pole
    });
    CHECK(planar < 1e-9);  // φ̇ stays 0 up to round-off (sin π ≠ 0 in floating point)
    REQUIRE((r.ok() || r.status == SimulationStatus::Stopped));
    return biggest / first;
  };
  const double at_resonance = amplitude(2 * w0), far = amplitude(3.3 * w0), slow = amplitude(1.4 * w0);
  INFO("growth at 2 w0: " << at_resonance << ", at 3.3 w0: " << far << ", at 1.4 w0: " << slow);
  CHECK(at_resonance > 10.0);
  CHECK(far < 2.0);
  CHECK(slow < 2.0);
}

TEST_CASE("a link reaching the pole of the angle chart stops the run with a clear error",
          "[simulation][errors]") {
  exodyn::Model m;
  m.addLink(exotest::makeLink("leg", exodyn::kBase, 5.0, 0.1, 0.5, 0.8, 1e4));
  exodyn::Data d(m);
  SimulationOptions o;
  o.t_end = 5.0;
  exodyn::sim::Simulator sim(m, std::vector<exodyn::LinkInputs>(1), o);
  Eigen::VectorXd q(3), qd(3);
  q << 0.3, -1.2, 0.8;  // falls towards ψ = −π/2, hanging straight down along g
  qd.setZero();
  double last_t = -1;
  const auto r = sim.run(q, qd, [&](const exodyn::sim::SimulationSample& x) {
    last_t = x.t;
    return true;
  });
  CHECK(r.status == SimulationStatus::Singular);
  CHECK(r.flag_name == "SINGULAR");
  CHECK_THAT(r.message, Catch::Contains("link 1 'leg'") && Catch::Contains("cos psi") &&
                            Catch::Contains("at t = "));
  CHECK(r.t_final > 0.0);
  CHECK(r.t_final < 5.0);
  CHECK(last_t == Approx(r.t_final));  // the last good state is reported as a sample
}

TEST_CASE("a start on the pole is refused", "[simulation][errors]") {
  exodyn::Model m;
  m.addLink(exotest::makeLink("leg", exodyn::kBase, 5.0, 0.1, 0.5, 0.8));
  exodyn::sim::Simulator sim(m, std::vector<exodyn::LinkInputs>(1), SimulationOptions());
  Eigen::VectorXd q(3), qd = Eigen::VectorXd::Zero(3);
  q << 0.0, -M_PI / 2, 0.8;
  const auto r = sim.run(q, qd, nullptr);
  CHECK(r.status != SimulationStatus::Completed);
  CHECK_THAT(r.message, Catch::Contains("link 1 'leg'"));
}

TEST_CASE("non-finite values stop the run with CVODE's flag and the component", "[simulation][errors]") {
  exodyn::Model m;
  m.addLink(exotest::makeLink("arm", exodyn::kBase, 1.0, 0.01, 0.5, 0.5, 1e3));
  std::vector<exodyn::LinkInputs> in(1);
  // Tables and configs refuse non-finite numbers, so overflow instead: a torque of
  // amplitude DBL_MAX, zero at t = 0, drives the accelerations to infinity at once.
  in[0].torque_psi = Torque::open(Signal::sine(0.0, std::numeric_limits<double>::max(), 10.0, 0.0));
  SimulationOptions o;
  o.t_end = 1.0;
  exodyn::sim::Simulator sim(m, in, o);
  Eigen::VectorXd q(3), qd = Eigen::VectorXd::Zero(3);
  q << 0.0, 0.3, 0.5;
  int rows = 0;
  const auto r = sim.run(q, qd, [&](const exodyn::sim::SimulationSample&) {
    ++rows;
    return true;
  });
  CHECK(r.status == SimulationStatus::Failed);
  CHECK(r.flag_name.rfind("CV_", 0) == 0);
  CHECK_THAT(r.message, Catch::Contains("CVODE failed at t = ") && Catch::Contains("non-finite value at t = ") && Catch::Contains("= inf"));
  CHECK(rows >= 1);
}

TEST_CASE("the step budget and impossible tolerances fail cleanly", "[simulation][errors]") {
  const auto m = undamped({-1, 0}, 15, 1e6);
  const auto s = gentle(m, 15);
  SECTION("step budget") {
    SimulationOptions o;
    o.t_end = 10.0;
    o.max_steps = 50;
    exodyn::sim::Simulator sim(m, std::vector<exodyn::LinkInputs>(2), o);
    std::vector<double> times;
    Eigen::VectorXd last_q;
    const auto r = sim.run(s.q, s.qd, [&](const exodyn::sim::SimulationSample& x) {
      times.push_back(x.t);
      last_q = x.system.q();
      return true;
    });
    CHECK(r.status == SimulationStatus::Failed);
    CHECK(r.flag_name == "CV_TOO_MUCH_WORK");
    CHECK_THAT(r.message, Catch::Contains("max_steps = 50"));
    CHECK(r.stats.steps == 50);
    // The last good state is the final sample, at the time reached, off the output grid.
    REQUIRE(times.size() >= 2);
    CHECK(times.back() == r.t_final);
    CHECK(r.t_final > 0.0);
    CHECK(std::remainder(r.t_final, o.dt_out) != 0.0);
    CHECK(std::is_sorted(times.begin(), times.end()));
    CHECK(std::adjacent_find(times.begin(), times.end()) == times.end());
    CHECK(last_q.allFinite());
  }
  SECTION("Adams with fixed-point iteration on a stiff spring") {
    SimulationOptions o;
    o.t_end = 1.0;
    o.method = SimulationOptions::Method::Adams;
    o.max_step = 0.01;
    o.rtol = 1e-4;
    o.atol = 1e-6;
    o.max_steps = 20000;
    auto stiff = undamped({-1, 0}, 15, 1e12);
    exodyn::sim::Simulator sim(stiff, std::vector<exodyn::LinkInputs>(2), o);
    const auto r = sim.run(s.q, s.qd, nullptr);
    CHECK(r.status == SimulationStatus::Failed);
    CHECK(r.flag_name.rfind("CV_", 0) == 0);
    CHECK_THAT(r.message, Catch::Contains("CVODE failed at t = ") || Catch::Contains("max_steps"));
  }
  SECTION("a stop flag ends the run between output samples") {
    SimulationOptions o;
    o.t_end = 10.0;
    o.dt_out = 5.0;  // samples at 0, 5, 10 only
    volatile std::sig_atomic_t flag = 0;
    o.stop_flag = &flag;
    exodyn::sim::Simulator sim(m, std::vector<exodyn::LinkInputs>(2), o);
    int samples = 0;
    const auto r = sim.run(s.q, s.qd, [&](const exodyn::sim::SimulationSample&) {
      ++samples;
      flag = 1;  // as a signal handler would, right after the first sample
      return true;
    });
    CHECK(r.status == SimulationStatus::Stopped);
    CHECK(samples == 1);
    CHECK(r.t_final < 5.0);
    CHECK(r.stats.steps == 0);
  }
  SECTION("BDF handles k = 1e6") {
    SimulationOptions o;
    o.t_end = 1.0;
    exodyn::sim::Simulator sim(m, std::vector<exodyn::LinkInputs>(2), o);
    const auto r = sim.run(s.q, s.qd, nullptr);
    CHECK(r.ok());
    CHECK(r.stats.jac_evals > 0);
  }
  SECTION("bad options") {
    SimulationOptions o;
    o.atol_vector = {1e-8};
    exodyn::sim::Simulator sim(m, std::vector<exodyn::LinkInputs>(2), o);
    const auto r = sim.run(s.q, s.qd, nullptr);
    CHECK(r.flag_name == "BAD_INPUT");
    CHECK_THAT(r.message, Catch::Contains("atol: expected 12 entries"));
  }
}

TEST_CASE("checkOptions: every option's range, in one list", "[simulation]") {
  using exodyn::sim::checkOptions;
  CHECK(checkOptions(SimulationOptions{}, 4).empty());
  auto with = [](auto set) {
    SimulationOptions o;
    set(o);
    return checkOptions(o, 4);
  };
  CHECK(with([](SimulationOptions& o) { o.t_start = 2.0; o.t_end = 1.0; }) ==
        "t_end must be > 2 [s], found 1");
  CHECK(with([](SimulationOptions& o) { o.dt_out = 0.0; }) == "dt_out must be > 0 [s], found 0");
  CHECK(with([](SimulationOptions& o) { o.rtol = -1.0; }) == "rtol must be > 0, found -1");
  CHECK(with([](SimulationOptions& o) { o.atol = std::nan(""); }) == "atol must be > 0, found nan");
  CHECK(with([](SimulationOptions& o) { o.max_step = -0.5; }) == "max_step must be >= 0 [s], found -0.5");
  CHECK(with([](SimulationOptions& o) { o.cos_psi_margin = 1.0; }) ==
        "cos_psi_margin must be in [0, 1), found 1");
  CHECK(with([](SimulationOptions& o) { o.length_margin = -0.1; }) ==
        "length_margin must be in [0, 1), found -0.1");
  CHECK(with([](SimulationOptions& o) { o.t_end = 1e300; o.dt_out = 1e-300; }) ==
        "(t_end - t_start) / dt_out = inf output samples, more than 1e15");
  CHECK(with([](SimulationOptions& o) { o.atol_vector = {1e-8, 1e-8, 1e-8}; }) ==
        "atol: expected 4 entries (one per state component)");
  CHECK(with([](SimulationOptions& o) { o.atol_vector = {1e-8, 0.0, 1e-8, 1e-8}; }) ==
        "atol: every entry must be > 0, found 0");
  CHECK(with([](SimulationOptions& o) { o.max_steps = 0; }) == "max_steps must be > 0");
}

TEST_CASE("tables interpolate linearly, by natural and by periodic cubic splines", "[inputs]") {
  using exodyn::Table;
  const std::vector<double> t = {0.0, 0.5, 1.0, 1.5, 2.0};
  std::vector<double> v;
  for (double x : t) v.push_back(std::sin(M_PI * x));  // one period of sin(πt)
  double val, rate, acc;
  Table lin(t, v, Table::Interpolation::Linear, false);
  lin.eval(0.25, val, rate, acc);
  CHECK(val == Approx(0.5));
  CHECK(rate == Approx(2.0));
  lin.eval(5.0, val, rate, acc);  // held at the end value
  CHECK(val == Approx(v.back()).margin(1e-15));
  CHECK(rate == 0.0);
  Table per(t, v, Table::Interpolation::Cubic, true);
  // Continuity of value, rate and acceleration across the wrap t = 2 ≡ 0.
  double v1, r1, a1, v2, r2, a2;
  per.eval(2.0 - 1e-9, v1, r1, a1);
  per.eval(2.0 + 1e-9, v2, r2, a2);
  CHECK(v1 == Approx(v2).margin(1e-8));
  CHECK(r1 == Approx(r2).margin(1e-6));
  CHECK(a1 == Approx(a2).margin(1e-6));
  // A spline through knots reproduces them and approximates sin(πt) to a few per cent.
  per.eval(1.0, val, rate, acc);
  CHECK(val == Approx(0.0).margin(1e-12));
  per.eval(0.25, val, rate, acc);
  CHECK(val == Approx(std::sin(M_PI * 0.25)).epsilon(0.05));
  per.eval(0.25 + 2.0 * 7, v2, r2, a2);  // periodic
  CHECK(v2 == Approx(val));
  // Derivatives are consistent with the value (central differences).
  double vp, vm, dummy;
  per.eval(0.3 + 1e-6, vp, dummy, dummy);
  per.eval(0.3 - 1e-6, vm, dummy, dummy);
  per.eval(0.3, val, rate, acc);
  CHECK(rate == Approx((vp - vm) / 2e-6).epsilon(1e-6));
  CHECK_THROWS_WITH(Table({0.0, 0.0}, {1.0, 2.0}, Table::Interpolation::Linear, false),
                    Catch::Contains("increase strictly"));
  CHECK_THROWS_WITH(Table({0.0, 1.0}, {1.0, 2.0}, Table::Interpolation::Cubic, true),
                    Catch::Contains("periodic"));
}

TEST_CASE("cubic tables are C2 splines through their knots, natural or periodic, for any size",
          "[inputs]") {
  using exodyn::Table;
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> step(0.05, 0.6), val(-2.0, 2.0);
  // The defining properties, checked at the knots from the evaluated interpolant: it passes
  // through the knots, its rate and acceleration are continuous there (C2), and the ends
  // have zero acceleration (natural) or match across the wrap (periodic).
  for (int rows : {2, 3, 4, 5, 17, 400}) {
    for (bool periodic : {false, true}) {
      std::vector<double> t{0.3}, v{val(rng)};
      for (int k = 1; k < rows; ++k) {
        t.push_back(t.back() + step(rng));
        v.push_back(val(rng));
      }
      if (periodic) v.back() = v.front();
      const Table tab(t, v, Table::Interpolation::Cubic, periodic);
      INFO("rows " << rows << (periodic ? " periodic" : " natural"));
      double scale = 0.0, x, xr, xa;
      for (std::size_t k = 0; k < t.size(); ++k) {
        tab.eval(t[k], x, xr, xa);
        CHECK(x == Approx(v[k]).margin(1e-12));
        scale = std::max(scale, std::abs(xa));
      }
      const double e = 1e-7;
      for (std::size_t k = periodic ? 0 : 1; k + 1 < t.size(); ++k) {
        double l, lr, la, r, rr, ra;
        tab.eval((k == 0 ? t.back() : t[k]) - e, l, lr, la);
        tab.eval(t[k] + e, r, rr, ra);
        CHECK(lr == Approx(rr).margin(1e-5 * (1.0 + scale)));
        CHECK(la == Approx(ra).margin(1e-5 * (1.0 + scale)));
      }
      if (!periodic) {
        tab.eval(t.front() + 1e-12, x, xr, xa);
        CHECK(xa == Approx(0.0).margin(1e-9 * (1.0 + scale)));
        tab.eval(t.back() - 1e-12, x, xr, xa);
        CHECK(xa == Approx(0.0).margin(1e-9 * (1.0 + scale)));
      }
    }
  }
  // 200k rows: O(n) setup (a dense solve would need 320 GB).
  std::vector<double> t(200000), v(200000);
  for (std::size_t k = 0; k < t.size(); ++k) {
    t[k] = 1e-3 * static_cast<double>(k);
    v[k] = std::sin(t[k]);
  }
  v.back() = v.front();
  const Table big(t, v, Table::Interpolation::Cubic, true);
  double x, xr, xa;
  big.eval(100.00005, x, xr, xa);
  CHECK(x == Approx(std::sin(100.00005)).margin(1e-9));
  CHECK(xr == Approx(std::cos(100.00005)).margin(1e-6));
}

TEST_CASE("the O(n) and the dense right-hand sides agree, with and without prescribed lengths",
          "[simulation][recursive]") {
  for (const auto& parents : {std::vector<int>{-1, 0, 1}, std::vector<int>{-1, 0, 1, 0, 3},
                              std::vector<int>{-1, 0, 1, -1, 3, 4}, exotest::chainParents(12)}) {
    const auto m = exotest::makeModel(parents, 21);
    for (int prescribed_every : {0, 2, 1}) {
      std::vector<exodyn::LinkInputs> in(parents.size());
      for (std::size_t i = 0; i < in.size(); ++i) {
        in[i].torque_psi = Torque::pd(Signal::sine(0.1, 0.2, 2.0, 0.0), 30.0, 2.0);
        in[i].axial_force = Signal::sine(0.0, 10.0, 9.0, 0.2);
        if (prescribed_every && i % static_cast<std::size_t>(prescribed_every) == 0) {
          in[i].length_mode = LengthMode::Prescribed;
          in[i].delta_length = Signal::sine(0.0, 0.01, 5.0, 0.1 * double(i));
        }
      }
      exodyn::sim::SimulationSystem fast(m, in), dense(m, in);
      dense.useDense(true);
      const auto s = exotest::randomState(m, 22);
      std::vector<double> y(static_cast<std::size_t>(fast.nstate())), a(y.size()), b(y.size());
      fast.packState(s.q, s.qd, y.data());
      REQUIRE(fast.rhs(0.37, y.data(), a.data()));
      REQUIRE(dense.rhs(0.37, y.data(), b.data()));
      const Eigen::Map<Eigen::VectorXd> va(a.data(), fast.nstate()), vb(b.data(), fast.nstate());
      INFO(parents.size() << " links, prescribed every " << prescribed_every << ": rel err " << exotest::relErr(va, vb));
      CHECK(closeRel(va, vb, 1e-10));
      fast.actuatorOutputs();
      dense.actuatorOutputs();
      CHECK(closeRel(fast.actuatorForces(), dense.actuatorForces(), 1e-10));
    }
  }
}

// ---- joint motors and external forces (issue 10 §1, §3; docs/simulation.md §2.4) -------

namespace {

/// A z-up leg: thigh on a left hip (flexion, abduction), shank on a knee hinge, foot on a
/// knee-like hinge (a joint whose parent is not a root). Gravity −z.
struct ZupLeg {
  exodyn::Model model;
  exodyn::Joints joints;
  ZupLeg() : model(exotest::makeModel({-1, 0, 1}, 31)), joints(3) {
    model.setGravity(Eigen::Vector3d(0, 0, -9.81));
    joints.setJoint(0, exodyn::Joint::hip(exodyn::Side::Left));
    joints.setJoint(1, exodyn::Joint::knee());
    joints.setJoint(2, exodyn::Joint::hinge(exodyn::axes::hipFlexion(), exodyn::axes::down()));
  }
  /// (q, q̇) from joint angles θ (2 × 3) and rates, lengths at rest.
  exotest::State state(const Eigen::Matrix<double, 2, 3>& th, const Eigen::Matrix<double, 2, 3>& thd) const {
    exotest::State s;
    s.q.setZero(model.nq());
    s.qd.setZero(model.nq());
    for (int i = 0; i < 3; ++i) s.q[model.idxLength(i)] = model.link(i).rest_length;
    exodyn::JointData jd(model);
    exodyn::configurationFromJointAngles(model, joints, jd, th, thd, s.q, s.qd);
    return s;
  }
};

const double kDeg = 3.14159265358979323846 / 180.0;

}  // namespace

TEST_CASE("joint motors and external forces close the energy balance", "[simulation][physics][joints]") {
  ZupLeg leg;
  std::vector<exodyn::LinkInputs> in(3);
  in[0].joint_motor[0] = Torque::pd(Signal::sine(50 * kDeg, 10 * kDeg, 3.0, 0.0), 400.0, 20.0);
  in[0].joint_motor[1] = Torque::open(Signal::sine(0.5, 2.0, 4.0, 0.3));
  in[1].joint_motor[0] = Torque::pd(Signal::sine(25 * kDeg, 10 * kDeg, 3.0, 0.0), 200.0, 10.0);
  in[1].joint_motor[1] = Torque::open(Signal::constant(7.0));  // a hinge's second: not a motor
  in[2].joint_motor[0] = Torque::open(Signal::sine(0.0, 1.0, 5.0, 0.0));
  in[2].axial_force = Signal::sine(0.0, 20.0, 15.0, 0.0);
  in[1].length_mode = LengthMode::Prescribed;
  in[1].delta_length = Signal::sine(0.0, 0.01, 6.0, 0.2);
  // An absolute torque on the link that carries motors: its power is its own input's alone.
  in[0].torque_phi = Torque::open(Signal::sine(0.0, 0.5, 2.0, 0.0));
  std::vector<exodyn::ExternalForce> ext(2);
  ext[0].link = 1;  // on the prescribed link: part of Q on its length
  ext[0].at = 0.4;
  ext[0].force[1] = Signal::sine(2.0, 10.0, 5.0, 1.0);
  ext[0].force[2] = Signal::constant(10.0);
  // At the foot of the link with the axial force: Q on that length holds both, and each
  // actuator's power must count only its own force (a 6 J error before Q_inputs_).
  ext[1].link = 2;
  ext[1].force[0] = Signal::sine(0.0, 4.0, 7.0, 0.0);
  ext[1].force[2] = Signal::constant(-8.0);
  Eigen::Matrix<double, 2, 3> th, thd;
  th << 50 * kDeg, 25 * kDeg, 10 * kDeg, 0.05, 0.0, 0.0;
  thd.setZero();
  const auto s = leg.state(th, thd);
  for (bool dense : {false, true})
    for (double rtol : {1e-6, 1e-9}) {
      SimulationOptions o;
      o.t_end = 2.0;
      o.rtol = rtol;
      o.atol = rtol * 1e-2;
      exodyn::sim::Simulator sim(leg.model, in, leg.joints, ext, o);
      sim.system().useDense(dense);
      double E_scale = 0.0;
      const auto r = sim.run(s.q, s.qd, [&](const exodyn::sim::SimulationSample& x) {
        E_scale = std::max({E_scale, std::abs(x.T), std::abs(x.V), std::abs(x.work_in)});
        return true;
      });
      INFO("dense " << dense << ", rtol " << rtol << ": " << r.message << "; residual " << r.max_energy_residual
                    << " of scale " << E_scale << ", W_in " << r.work_in);
      REQUIRE(r.ok());
      CHECK(r.max_energy_residual <= 100 * rtol * E_scale);
      std::vector<std::string> names;
      for (const auto& w : r.work) names.push_back(w.name);
      CHECK(names == std::vector<std::string>{"M_phi_1", "F_2", "Fa_3", "tau1_1", "tau2_1", "tau1_2", "tau1_3",
                                              "Fy_ext_1", "Fz_ext_1", "Fx_ext_2", "Fz_ext_2"});
      double motors = 0.0;
      for (const auto& w : r.work) {
        CHECK(w.positive >= 0.0);
        CHECK(w.negative <= 0.0);
        if (w.name.rfind("tau", 0) == 0 || w.name.find("_ext_") != std::string::npos) motors += w.positive - w.negative;
      }
      CHECK(motors > 1.0);  // the new actuators do work
    }
}

TEST_CASE("the joint-motor and external-force powers are Q^T qdot of their generalized forces",
          "[simulation][joints]") {
  ZupLeg leg;
  std::vector<exodyn::LinkInputs> in(3);
  in[0].joint_motor[0] = Torque::open(Signal::constant(3.0));
  in[0].joint_motor[1] = Torque::open(Signal::constant(-2.0));
  in[1].joint_motor[0] = Torque::open(Signal::constant(1.5));
  in[2].joint_motor[0] = Torque::open(Signal::constant(-0.7));
  std::vector<exodyn::ExternalForce> ext(1);
  ext[0].link = 2;
  ext[0].at = 0.6;
  for (int c = 0; c < 3; ++c) ext[0].force[c] = Signal::constant(1.0 + c);
  exodyn::sim::SimulationSystem sys(leg.model, in, leg.joints, ext), bare(leg.model, std::vector<exodyn::LinkInputs>(3));
  Eigen::Matrix<double, 2, 3> th, thd;
  th << 40 * kDeg, 30 * kDeg, 20 * kDeg, 0.1, 0.0, 0.0;
  thd << 0.5, -0.3, 0.2, 0.4, 0.0, 0.0;
  const auto s = leg.state(th, thd);
  std::vector<double> y(static_cast<std::size_t>(sys.nstate())), yd(y.size());
  sys.packState(s.q, s.qd, y.data());
  REQUIRE(sys.rhs(0.0, y.data(), yd.data()));
  REQUIRE(bare.rhs(0.0, y.data(), yd.data()));
  sys.actuatorOutputs();
  const Eigen::VectorXd Qnew = sys.Q() - bare.Q();
  CHECK(std::abs(sys.actuatorPowers().sum() - Qnew.dot(s.qd)) <= 1e-12 * (1 + std::abs(Qnew.dot(s.qd))));
  // The joint angles and rates of the outputs are the ones the state was made from.
  const auto& jd = sys.jointOutputs();
  CHECK(closeRel(Eigen::MatrixXd(jd.theta.leftCols(3).topRows(2)).row(0), Eigen::MatrixXd(th).row(0), 1e-12));
  CHECK(std::abs(jd.theta(1, 0) - th(1, 0)) < 1e-12);
  CHECK(std::abs(jd.theta_dot(0, 1) - thd(0, 1)) < 1e-12);
  CHECK(std::abs(sys.actuatorForces()[0] - 3.0) == 0.0);
}

TEST_CASE("a hip motor about the world z axis on a root link is today's force.phi", "[simulation][joints]") {
  // The measured property of issue 10: Q_phi = tau (a root's default joint is the chart's,
  // a1 = z). Same signal as force.phi and as the motor of axis 1: the same trajectory.
  auto m = exotest::makeModel({-1, 0}, 41);
  m.setGravity(Eigen::Vector3d(-9.81, 0, 0));
  std::vector<exodyn::LinkInputs> a(2), b(2);
  const Signal sig = Signal::sine(0.3, 2.0, 4.0, 0.2);
  a[0].torque_phi = Torque::open(sig);
  b[0].joint_motor[0] = Torque::open(sig);
  exodyn::Joints joints(2);
  joints.setJoint(0, exodyn::Joint::cardan(exodyn::axes::z(), -exodyn::axes::y(), exodyn::axes::x()));
  const auto s = gentle(m, 41);
  SimulationOptions o;
  o.t_end = 1.0;
  o.rtol = 1e-10;
  o.atol = 1e-12;
  std::vector<Eigen::VectorXd> qa, qb;
  std::vector<double> Wa, Wb;
  exodyn::sim::Simulator sa(m, a, o), sb(m, b, joints, {}, o);
  const auto ra = sa.run(s.q, s.qd, [&](const exodyn::sim::SimulationSample& x) {
    qa.push_back(x.system.q());
    Wa.push_back(x.work_in);
    return true;
  });
  const auto rb = sb.run(s.q, s.qd, [&](const exodyn::sim::SimulationSample& x) {
    qb.push_back(x.system.q());
    Wb.push_back(x.work_in);
    return true;
  });
  REQUIRE(ra.ok());
  REQUIRE(rb.ok());
  REQUIRE(qa.size() == qb.size());
  REQUIRE(rb.work.size() == 1);
  CHECK(rb.work[0].name == "tau1_1");
  double worst = 0.0;
  for (std::size_t k = 0; k < qa.size(); ++k) worst = std::max(worst, (qa[k] - qb[k]).cwiseAbs().maxCoeff());
  INFO("largest difference of q " << worst);
  CHECK(worst <= 1e-9);
  CHECK(std::abs(Wa.back() - Wb.back()) <= 1e-8 * (1 + std::abs(Wa.back())));
  CHECK(std::abs(ra.work[0].positive - rb.work[0].positive) <= 1e-8 * (1 + ra.work[0].positive));
}

TEST_CASE("PD joint motors hold a z-up leg at its reference joint angles", "[simulation][joints]") {
  ZupLeg leg;
  Eigen::Matrix<double, 2, 3> th, thd;
  th << 50 * kDeg, 25 * kDeg, 15 * kDeg, 5 * kDeg, 0.0, 0.0;
  thd.setZero();
  const auto s = leg.state(th, thd);
  for (bool motors : {true, false}) {
    std::vector<exodyn::LinkInputs> in(3);
    if (motors)
      for (int i = 0; i < 3; ++i)
        for (int k = 0; k < (i == 0 ? 2 : 1); ++k)
          in[static_cast<std::size_t>(i)].joint_motor[k] = Torque::pd(Signal::constant(th(k, i)), 3000.0, 60.0);
    SimulationOptions o;
    o.t_end = 1.5;
    o.dt_out = 0.05;
    exodyn::sim::Simulator sim(leg.model, in, leg.joints, {}, o);
    double worst = 0.0;
    const auto r = sim.run(s.q, s.qd, [&](const exodyn::sim::SimulationSample& x) {
      const auto& jd = x.system.jointOutputs();
      for (int i = 0; i < 3; ++i)
        for (int k = 0; k < (i == 0 ? 2 : 1); ++k) worst = std::max(worst, std::abs(jd.theta(k, i) - th(k, i)));
      return true;
    });
    INFO((motors ? "with" : "without") << " motors: " << r.message << "; largest joint-angle error " << worst);
    if (motors) {
      REQUIRE(r.ok());
      CHECK(worst < 0.03);  // the static error: gravity torque / kp
    } else {
      CHECK(worst > 0.2);  // the leg falls
    }
  }
}

TEST_CASE("method erk: a pole crossing stops the run at the margin, as with CVODE", "[simulation][errors][erk]") {
  exodyn::Model m;
  m.addLink(exotest::makeLink("leg", exodyn::kBase, 5.0, 0.1, 0.5, 0.8, 1e4));
  Eigen::VectorXd q(3), qd = Eigen::VectorXd::Zero(3);
  q << 0.3, -1.2, 0.8;  // falls towards ψ = −π/2
  double t_cvode = 0;
  for (auto method : {SimulationOptions::Method::BDF, SimulationOptions::Method::ERK}) {
    SimulationOptions o;
    o.t_end = 5.0;
    o.method = method;
    exodyn::sim::Simulator sim(m, std::vector<exodyn::LinkInputs>(1), o);
    double last_t = -1, last_cos = 0;
    const auto r = sim.run(q, qd, [&](const exodyn::sim::SimulationSample& x) {
      last_t = x.t;
      last_cos = std::abs(std::cos(x.system.q()[1]));
      return true;
    });
    CHECK(r.status == SimulationStatus::Singular);
    CHECK_THAT(r.message, Catch::Contains("link 1 'leg'") && Catch::Contains("cos psi"));
    CHECK(last_t == Approx(r.t_final));
    CHECK(last_cos == Approx(o.cos_psi_margin).epsilon(1e-6));  // stopped at the margin itself
    if (method == SimulationOptions::Method::BDF) t_cvode = r.t_final;
    else CHECK(r.t_final == Approx(t_cvode).epsilon(1e-6));
  }
}

namespace {
/// One link (k as given) from (φ, ψ, l) = (0.3, −0.2, 0.8) at rest, run with `o`.
exodyn::sim::SimulationResult runOneLink(double k, const SimulationOptions& o) {
  exodyn::Model m;
  m.addLink(exotest::makeLink("leg", exodyn::kBase, 5.0, 0.1, 0.5, 0.8, k));
  exodyn::sim::Simulator sim(m, std::vector<exodyn::LinkInputs>(1), o);
  Eigen::VectorXd q(3), qd = Eigen::VectorXd::Zero(3);
  q << 0.3, -0.2, 0.8;
  return sim.run(q, qd, nullptr);
}
}  // namespace

TEST_CASE("method erk: order must be 5 or 8", "[simulation][errors][erk]") {
  SimulationOptions o;
  o.method = SimulationOptions::Method::ERK;
  o.order = 6;
  const auto r = runOneLink(1e4, o);
  CHECK(r.flag_name == "BAD_INPUT");
  CHECK(r.message == "order must be 5 or 8, found 6");
}

TEST_CASE("method auto: BDF for a stiff axial spring, Adams without one or at tight rtol", "[simulation][erk]") {
  for (double k : {0.0, 1e2, 1e7}) {
    SimulationOptions o;
    o.method = SimulationOptions::Method::Auto;
    o.t_end = 0.1;
    const auto r = runOneLink(k, o);
    REQUIRE(r.ok());
    // ω = sqrt(k / M_ll), M_ll = m n² = 1.25 kg: 0, 9, 2828 rad/s against kAutoStiffOmega.
    const double omega = std::sqrt(k / 1.25);
    CHECK(r.stats.method == (omega > exodyn::sim::kAutoStiffOmega ? SimulationOptions::Method::BDF
                                                                  : SimulationOptions::Method::Adams));
    o.rtol = 1e-11;  // tight: Adams whatever the springs
    CHECK(runOneLink(k, o).stats.method == SimulationOptions::Method::Adams);
  }
  CHECK(exodyn::sim::kAutoStiffOmega < std::sqrt(1e7 / 1.25));  // both outcomes are tested
  CHECK(exodyn::sim::kAutoStiffOmega > std::sqrt(1e2 / 1.25));
}

namespace {
/// A tree of four links (a root, a child with a grandchild, a second child), links 1 and 3
/// rigid or prescribed with delta = 0, no dampers: free motion under gravity.
struct RigidCase {
  exodyn::Model model;
  Eigen::VectorXd q0, qd0;
  RigidCase() {
    model.setGravity(Eigen::Vector3d(-9.81, 0, 0));
    model.addLink(exotest::makeLink("a", exodyn::kBase, 7.0, 0.12, 0.43, 0.45, 1e4));
    model.addLink(exotest::makeLink("b", 0, 3.5, 0.05, 0.43, 0.43, 2e3));
    model.addLink(exotest::makeLink("c", 1, 1.2, 0.006, 0.43, 0.25, 1e4, 3.0));
    model.addLink(exotest::makeLink("d", 0, 1.0, 0.0075, 1.0, 0.3, 5e2));
    q0.resize(12);
    qd0.resize(12);
    q0 << 2.8, 3.0, 1.7, 2.5, 0.05, -0.03, 0.02, 0.1, 0.45, 0.44, 0.25, 0.31;
    qd0 << -1.5, 2.0, 0.5, 1.0, 0.2, -0.1, 0.3, 0.2, 0.0, 0.1, 0.0, -0.2;
  }
  std::vector<exodyn::LinkInputs> inputs(LengthMode mode) const {
    std::vector<exodyn::LinkInputs> in(4);
    in[0].length_mode = in[2].length_mode = mode;
    return in;
  }
};
}  // namespace

TEST_CASE("rigid links: the motion and forces of prescribed delta = 0, without its cost",
          "[simulation][rigid]") {
  const RigidCase rc;
  for (auto method : {SimulationOptions::Method::BDF, SimulationOptions::Method::ERK}) {
    SimulationOptions o;
    o.t_end = 2.0;
    o.dt_out = 0.05;
    o.rtol = 1e-11;
    o.atol = 1e-12;
    o.method = method;
    struct Sample { Eigen::VectorXd q, qd, F; };
    auto run = [&](LengthMode mode, bool dense, std::vector<Sample>& out) {
      exodyn::sim::Simulator sim(rc.model, rc.inputs(mode), o);
      sim.system().useDense(dense);
      const auto r = sim.run(rc.q0, rc.qd0, [&](const exodyn::sim::SimulationSample& s) {
        out.push_back({s.system.q(), s.system.qd(), s.system.actuatorForces()});
        return true;
      });
      REQUIRE(r.ok());
      CHECK(sim.system().nstate() == 2 * (8 + 2));  // angles of 4 links, 2 elastic lengths
      return r;
    };
    std::vector<Sample> rigid, presc, dense;
    const auto rr = run(LengthMode::Rigid, false, rigid);
    const auto rp = run(LengthMode::Prescribed, false, presc);
    run(LengthMode::Rigid, true, dense);  // the dense Cholesky of M_ff: an independent path
    REQUIRE(rigid.size() == presc.size());
    REQUIRE(rigid.size() == dense.size());
    double dq = 0, dF = 0, dd = 0;
    for (std::size_t k = 0; k < rigid.size(); ++k) {
      CHECK(rigid[k].q[8] == 0.45);  // l = l0 exactly
      CHECK(rigid[k].qd[10] == 0.0);
      dq = std::max(dq, (rigid[k].q - presc[k].q).lpNorm<Eigen::Infinity>());
      dF = std::max(dF, (rigid[k].F - presc[k].F).lpNorm<Eigen::Infinity>());
      dd = std::max(dd, (rigid[k].q - dense[k].q).lpNorm<Eigen::Infinity>());
    }
    INFO("max |q_rigid - q_prescribed| " << dq << ", |F| " << dF << ", |q_rigid - q_dense| " << dd);
    CHECK(dq < 1e-12);  // the same equations, to round-off
    CHECK(dF < 1e-9);
    CHECK(dd < 1e-8);
    // The actuators F_1, F_3 are reported (the forces holding the lengths); no work, and
    // the energy is conserved (the only damper is on the elastic link c).
    REQUIRE(rr.work.size() == 2);
    CHECK(rr.work[0].name == "F_1");
    CHECK(rr.work[1].name == "F_3");
    CHECK(rr.work_in == 0.0);
    CHECK(rr.max_energy_residual < 1e-7);
    CHECK(std::abs(rigid.back().F[0]) > 1.0);  // carries the links below it
    // Prescribed delta = 0 integrates its zero work over every step; rigid does not.
    CHECK(rr.stats.output_evals < rp.stats.output_evals);
  }
}

TEST_CASE("rigid links: the O(n) constrained elimination equals the dense solve", "[simulation][rigid]") {
  // Every mix of elastic, prescribed and rigid links on a 6-link tree, at random states.
  const exodyn::Model model = exotest::makeModel({exodyn::kBase, 0, 1, 0, 3, exodyn::kBase}, 7);
  std::mt19937 gen(3);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  for (int mask = 0; mask < 729; mask += 17) {
    std::vector<exodyn::LinkInputs> in(6);
    for (int i = 0, m = mask; i < 6; ++i, m /= 3) {
      in[static_cast<std::size_t>(i)].length_mode = m % 3 == 0 ? LengthMode::Elastic : m % 3 == 1 ? LengthMode::Rigid : LengthMode::Prescribed;
      in[static_cast<std::size_t>(i)].delta_length = Signal::sine(0.01, 0.02, 5.0, 0.1 * i);
      in[static_cast<std::size_t>(i)].torque_phi = Torque::open(Signal::constant(0.2 * i));
    }
    exodyn::sim::SimulationSystem fast(model, in), slow(model, in);
    slow.useDense(true);
    Eigen::VectorXd q(18), qd(18);
    for (int i = 0; i < 6; ++i) {
      q[model.idxPhi(i)] = 3.0 * U(gen);
      q[model.idxPsi(i)] = 1.2 * U(gen);
      q[model.idxLength(i)] = model.link(i).rest_length * (1.0 + 0.1 * U(gen));
      qd[model.idxPhi(i)] = U(gen);
      qd[model.idxPsi(i)] = U(gen);
      qd[model.idxLength(i)] = 0.1 * U(gen);
    }
    std::vector<double> y(static_cast<std::size_t>(fast.nstate())), a(y.size()), b(y.size());
    fast.packState(q, qd, y.data());
    REQUIRE(fast.rhs(0.7, y.data(), a.data()));
    REQUIRE(slow.rhs(0.7, y.data(), b.data()));
    fast.actuatorOutputs();
    slow.actuatorOutputs();
    double e = 0;
    for (std::size_t k = 0; k < y.size(); ++k) e = std::max(e, std::abs(a[k] - b[k]) / (1.0 + std::abs(b[k])));
    INFO("mask " << mask);
    CHECK(e < 1e-10);
    CHECK((fast.actuatorForces() - slow.actuatorForces()).lpNorm<Eigen::Infinity>() <
          1e-9 * (1.0 + slow.actuatorForces().lpNorm<Eigen::Infinity>()));
  }
}
