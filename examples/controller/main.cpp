// Computed-torque (inverse-dynamics) tracking control of a three-link leg at 1 kHz, the loop
// closed through exodyn's simulator. README.md beside this file explains the control law,
// the model and the report; `exodyn_controller --help` lists the options.
//
// The controller runs on a fixed-size model (ModelTpl<double, 3>, DataTpl<double, 3>) with
// every workspace preallocated: its loop does not touch the heap, which this program checks
// by counting calls of operator new around each control step. The plant is a separate,
// dynamic-size exodyn::Model integrated by exodyn::sim::Simulator (CVODE), one run per period.
#include <exodyn/exodyn.hpp>
#include <exodyn/sim/simulator.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstddef>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <new>
#include <string>
#include <utility>
#include <vector>

// ---- heap-allocation counter ------------------------------------------------------------
// Replaces the global operator new in all its forms, so that every allocation is counted and
// freed consistently (a sanitizer's own nothrow or array new, paired with this file's
// delete, would be reported as a mismatch). Single-threaded program: a plain counter.
namespace {
std::size_t g_allocations = 0;
}  // namespace

void* operator new(std::size_t size) {
  ++g_allocations;
  if (void* p = std::malloc(size != 0 ? size : 1)) return p;
  throw std::bad_alloc();
}
void* operator new(std::size_t size, std::align_val_t align) {
  ++g_allocations;
  const std::size_t a = static_cast<std::size_t>(align);
  const std::size_t rounded = (std::max<std::size_t>(size, 1) + a - 1) / a * a;
  if (void* p = std::aligned_alloc(a, rounded)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t size) { return operator new(size); }
void* operator new[](std::size_t size, std::align_val_t align) { return operator new(size, align); }
void* operator new(std::size_t size, const std::nothrow_t&) noexcept {
  try {
    return operator new(size);
  } catch (...) {
    return nullptr;
  }
}
void* operator new[](std::size_t size, const std::nothrow_t& tag) noexcept {
  return operator new(size, tag);
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete(void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr int kLinks = 3;
constexpr int kAngles = 2 * kLinks;  // actuated: phi_1..3, psi_1..3
constexpr int kDofs = 3 * kLinks;    // q = [phi_1..3; psi_1..3; l_1..3]

// ---- the leg ------------------------------------------------------------------------------
// Thigh, shank and foot, in a chain from the hip (the fixed point O). Every link is elastic
// along its axis: a stiff spring (k = 1e5 N/m) and a damper, no axial actuator. Gravity is
// along -x, so the hanging leg lies on the equator of the angle chart (phi = pi, psi = 0),
// far from its poles psi = +-pi/2 (docs/simulation.md §4).
std::vector<exodyn::Link> legLinks() {
  //              name     mass  inertia com   l0    k      c
  struct Row { const char* name; double m, I, n, l0, k, c; };
  const Row rows[kLinks] = {
      {"thigh", 8.0, 0.14, 0.43, 0.45, 1.0e5, 300.0},
      {"shank", 3.5, 0.05, 0.43, 0.42, 1.0e5, 200.0},
      {"foot", 1.2, 0.006, 0.45, 0.20, 1.0e5, 100.0},
  };
  std::vector<exodyn::Link> links;
  for (int i = 0; i < kLinks; ++i) {
    exodyn::Link l;
    l.name = rows[i].name;
    l.parent = i - 1;  // a chain: link 0's parent is kBase (-1)
    l.mass = rows[i].m;
    l.inertia = rows[i].I;
    l.com_ratio = rows[i].n;
    l.rest_length = rows[i].l0;
    l.stiffness = rows[i].k;
    l.damping = rows[i].c;
    links.push_back(l);
  }
  return links;
}

template <int N>
exodyn::ModelTpl<double, N> makeLeg(double mass_scale) {
  exodyn::ModelTpl<double, N> model;
  for (exodyn::Link l : legLinks()) {
    l.mass *= mass_scale;
    l.inertia *= mass_scale;
    model.addLink(l);
  }
  model.setGravity(Eigen::Vector3d(-9.81, 0.0, 0.0));
  return model;
}

// ---- the reference ------------------------------------------------------------------------
// Smooth sines on the six (absolute) angles: a swing of the leg in the sagittal plane (phi:
// hip, knee, ankle — the foot held about horizontal, phi_3 near pi/2) and a slower lateral
// sway (psi). Value, rate and acceleration are exact.
struct Sine {
  double offset, amplitude, omega, phase;
};
constexpr double kW = 2.0 * kPi;  // 1 Hz
const Sine kReference[kAngles] = {
    {kPi, 0.35, kW, 0.0},             // phi_1 thigh
    {kPi, 0.30, kW, -0.6},            // phi_2 shank
    {kPi / 2, 0.25, kW, -0.9},        // phi_3 foot
    {0.0, 0.08, 0.5 * kW, 0.0},       // psi_1
    {0.0, 0.06, 0.5 * kW, 0.3},       // psi_2
    {0.0, 0.05, 0.5 * kW, 0.8},       // psi_3
};

using Vector6 = Eigen::Matrix<double, kAngles, 1>;
using Vector9 = Eigen::Matrix<double, kDofs, 1>;

void reference(double t, Vector6& r, Vector6& rd, Vector6& rdd) {
  for (int k = 0; k < kAngles; ++k) {
    const Sine& s = kReference[k];
    const double a = s.omega * t + s.phase;
    r[k] = s.offset + s.amplitude * std::sin(a);
    rd[k] = s.amplitude * s.omega * std::cos(a);
    rdd[k] = -s.amplitude * s.omega * s.omega * std::sin(a);
  }
}

// ---- the controller -----------------------------------------------------------------------
// Computed torque with passive elastic lengths (README.md: "The control law"). With
// v = q̈_ref + Kp e + Kd ė on the angles (a) and the measured lengths (p):
//   Law::Exact   — collocated partial feedback linearization: the passive rows
//                  M_pa v + M_pp q̈_p + h_p = 0 (no axial actuator) give q̈_p, then
//                  tau = M_aa v + M_ap q̈_p + h_a. One inverseDynamics with q̈ = [v; 0] gives
//                  r = M [v; 0] + h; then q̈_p = -M_pp⁻¹ r_p and tau = r_a + M_ap q̈_p.
//                  The angle error then obeys ë + Kd ė + Kp e = 0 exactly (between samples).
//   Law::Rigid   — the textbook law applied as if the lengths did not accelerate:
//                  tau = r_a, i.e. inverseDynamics with q̈_l = 0. Cheaper by one mass matrix;
//                  the neglected M_ap q̈_p acts as a disturbance.
enum class Law { Exact, Rigid };

class ComputedTorque {
 public:
  using Model3 = exodyn::ModelTpl<double, kLinks>;
  using Data3 = exodyn::DataTpl<double, kLinks>;
  static_assert(Data3::VectorQ::RowsAtCompileTime == kDofs, "fixed-size Data");
  static_assert(Data3::MatrixQ::RowsAtCompileTime == kDofs && Data3::MatrixQ::ColsAtCompileTime == kDofs,
                "fixed-size Data");

  ComputedTorque(Model3 model, double kp, double kd, Law law)
      : model_(std::move(model)), data_(model_), kp_(kp), kd_(kd), law_(law) {
    qdd_cmd_.setZero();
    tau_.setZero();
  }

  /// The torques on phi_1..3, psi_1..3 for the measured state (q, q̇) at time t.
  const Vector6& compute(double t, const Vector9& q, const Vector9& qd) {
    reference(t, ref_, ref_rate_, ref_acc_);
    qdd_cmd_.head<kAngles>() = ref_acc_ + kp_ * (ref_ - q.head<kAngles>()) +
                               kd_ * (ref_rate_ - qd.head<kAngles>());
    qdd_cmd_.tail<kLinks>().setZero();
    const Data3::VectorQ& r = exodyn::inverseDynamics(model_, data_, q, qd, qdd_cmd_);
    tau_ = r.head<kAngles>();
    if (law_ == Law::Exact) {
      r_passive_ = r.tail<kLinks>();
      const Data3::MatrixQ& M = exodyn::massMatrix(model_, data_, q);
      llt_.compute(M.bottomRightCorner<kLinks, kLinks>());
      qdd_passive_ = -llt_.solve(r_passive_);
      tau_.noalias() += M.topRightCorner<kAngles, kLinks>() * qdd_passive_;
    }
    return tau_;
  }

  const Vector6& referenceAngles() const { return ref_; }

 private:
  Model3 model_;
  Data3 data_;
  double kp_, kd_;
  Law law_;
  Vector6 ref_, ref_rate_, ref_acc_, tau_;
  Vector9 qdd_cmd_;
  Eigen::Vector3d r_passive_, qdd_passive_;
  Eigen::LLT<Eigen::Matrix3d> llt_;
};

// ---- the program --------------------------------------------------------------------------
struct Options {
  double duration = 2.0;     // [s]
  double rate = 1000.0;      // control rate [Hz]
  double omega_n = 40.0;     // closed-loop natural frequency of the angle error [rad/s]
  double mass_error = 0.0;   // relative error of the controller's masses and inertias
  Law law = Law::Exact;
  double max_error_bound = 1.0e-3;  // [rad]: exit 1 above (README.md, "Pass criteria")
  double rms_error_bound = 2.5e-4;  // [rad]
  std::string csv;
};

const char* kUsage =
    "usage: exodyn_controller [--duration S] [--rate HZ] [--omega-n W] [--law exact|rigid]\n"
    "                         [--mass-error F] [--max-error RAD] [--rms-error RAD] [--csv FILE]\n"
    "Computed-torque tracking of a three-link leg (examples/controller/README.md).\n"
    "Exit codes: 0 tracking within the bounds; 1 a bound exceeded; 2 bad usage;\n"
    "            3 the plant simulation failed; 4 the controller allocated heap memory.\n";

bool parseArgs(int argc, char** argv, Options& o) {
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--help" || a == "-h") {
      std::fputs(kUsage, stdout);
      std::exit(0);
    }
    if (i + 1 >= argc) return false;
    const std::string v = argv[++i];
    char* end = nullptr;
    const double x = std::strtod(v.c_str(), &end);
    const bool number = end != v.c_str() && *end == '\0' && std::isfinite(x);
    if (a == "--law" && (v == "exact" || v == "rigid")) o.law = v == "exact" ? Law::Exact : Law::Rigid;
    else if (a == "--csv") o.csv = v;
    else if (a == "--duration" && number && x > 0) o.duration = x;
    else if (a == "--rate" && number && x > 0) o.rate = x;
    else if (a == "--omega-n" && number && x > 0) o.omega_n = x;
    else if (a == "--mass-error" && number && x > -0.9) o.mass_error = x;
    else if (a == "--max-error" && number && x > 0) o.max_error_bound = x;
    else if (a == "--rms-error" && number && x > 0) o.rms_error_bound = x;
    else return false;
  }
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  Options opt;
  if (!parseArgs(argc, argv, opt)) {
    std::fputs(kUsage, stderr);
    return 2;
  }
  const double dt = 1.0 / opt.rate;
  const long steps = std::lround(opt.duration / dt);
  const double kp = opt.omega_n * opt.omega_n, kd = 2.0 * opt.omega_n;  // critically damped

  // The plant (the "real" leg) and the controller's model of it.
  const exodyn::Model plant = makeLeg<Eigen::Dynamic>(1.0);
  for (const exodyn::ModelIssue& issue : exodyn::validate(plant)) {
    std::fprintf(stderr, "model: %s\n", issue.full().c_str());
    return 2;
  }
  ComputedTorque controller(makeLeg<kLinks>(1.0 + opt.mass_error), kp, kd, opt.law);

  // Initial state: on the reference (angles and rates), each length at its static
  // equilibrium under gravity, k (l - l0) + ∂V_g/∂l = 0 (∂V_g/∂l does not depend on l).
  Eigen::VectorXd q(kDofs), qd(kDofs);
  {
    Vector6 r, rd, rdd;
    reference(0.0, r, rd, rdd);
    q << r, Eigen::Vector3d::Zero();
    qd << rd, Eigen::Vector3d::Zero();
    for (int i = 0; i < kLinks; ++i) q[plant.idxLength(i)] = plant.link(i).rest_length;
    exodyn::Data data(plant);
    const Eigen::VectorXd& g = exodyn::gravity(plant, data, q);
    for (int i = 0; i < kLinks; ++i)
      q[plant.idxLength(i)] -= g[plant.idxLength(i)] / plant.link(i).stiffness;
  }

  std::FILE* csv = nullptr;
  if (!opt.csv.empty()) {
    csv = std::fopen(opt.csv.c_str(), "w");
    if (!csv) {
      std::fprintf(stderr, "cannot write '%s'\n", opt.csv.c_str());
      return 2;
    }
    std::fputs("t,phi_1,phi_2,phi_3,psi_1,psi_2,psi_3,ref_phi_1,ref_phi_2,ref_phi_3,ref_psi_1,"
               "ref_psi_2,ref_psi_3,l_1,l_2,l_3,M_phi_1,M_phi_2,M_phi_3,M_psi_1,M_psi_2,M_psi_3\n",
               csv);
  }

  std::vector<double> step_time(static_cast<std::size_t>(steps));  // [s], per control step
  double sum_sq = 0.0, max_err = 0.0;
  long n_err = 0, alloc_steps = 0, plant_steps = 0, plant_rhs = 0;
  Vector6 max_err_coord = Vector6::Zero(), max_tau = Vector6::Zero();
  Eigen::Vector3d max_dl = Eigen::Vector3d::Zero();  // max |l - l0| per link
  Vector9 q_meas, qd_meas;                            // the controller's sensor buffers
  Eigen::VectorXd q_next(kDofs), qd_next(kDofs);
  Vector6 ref_now, unused_rate, unused_acc;

  auto track = [&](double t) {  // error between the reference and the plant at time t
    reference(t, ref_now, unused_rate, unused_acc);
    for (int k = 0; k < kAngles; ++k) {
      const double e = std::abs(ref_now[k] - q[k]);
      sum_sq += e * e;
      max_err = std::max(max_err, e);
      max_err_coord[k] = std::max(max_err_coord[k], e);
      ++n_err;
    }
    for (int i = 0; i < kLinks; ++i)
      max_dl[i] = std::max(max_dl[i], std::abs(q[plant.idxLength(i)] - plant.link(i).rest_length));
  };

  const auto wall0 = std::chrono::steady_clock::now();
  for (long k = 0; k < steps; ++k) {
    const double t = static_cast<double>(k) * dt;
    track(t);

    // ---- the controller: sensors in, torques out (timed; no heap) ----
    q_meas = q;
    qd_meas = qd;
    const std::size_t allocs_before = g_allocations;
    const auto c0 = std::chrono::steady_clock::now();
    const Vector6& tau = controller.compute(t, q_meas, qd_meas);
    const auto c1 = std::chrono::steady_clock::now();
    if (g_allocations != allocs_before) ++alloc_steps;
    step_time[static_cast<std::size_t>(k)] = std::chrono::duration<double>(c1 - c0).count();
    max_tau = max_tau.cwiseMax(tau.cwiseAbs());

    if (csv) {
      std::fprintf(csv, "%.6f", t);
      for (int j = 0; j < kAngles; ++j) std::fprintf(csv, ",%.9g", q[j]);
      for (int j = 0; j < kAngles; ++j) std::fprintf(csv, ",%.9g", ref_now[j]);
      for (int j = 0; j < kLinks; ++j) std::fprintf(csv, ",%.9g", q[plant.idxLength(j)]);
      for (int j = 0; j < kAngles; ++j) std::fprintf(csv, ",%.9g", tau[j]);
      std::fputc('\n', csv);
    }

    // ---- the plant: torques held constant over the period (zero-order hold) ----
    std::vector<exodyn::LinkInputs> inputs(kLinks);  // lengths elastic, no axial force
    for (int i = 0; i < kLinks; ++i) {
      inputs[static_cast<std::size_t>(i)].torque_phi =
          exodyn::Torque::open(exodyn::Signal::constant(tau[i]));
      inputs[static_cast<std::size_t>(i)].torque_psi =
          exodyn::Torque::open(exodyn::Signal::constant(tau[kLinks + i]));
    }
    exodyn::sim::SimulationOptions so;
    so.t_start = t;
    so.t_end = static_cast<double>(k + 1) * dt;
    so.dt_out = dt;
    exodyn::sim::Simulator sim(plant, std::move(inputs), so);
    bool reached = false;
    const exodyn::sim::SimulationResult res =
        sim.run(q, qd, [&](const exodyn::sim::SimulationSample& s) {
          if (s.t >= so.t_end) {
            q_next = s.system.q();
            qd_next = s.system.qd();
            reached = true;
          }
          return true;
        });
    if (!res.ok() || !reached) {
      std::fprintf(stderr, "plant simulation failed at t = %g s: %s\n", t,
                   res.message.empty() ? "no final sample" : res.message.c_str());
      return 3;
    }
    plant_steps += res.stats.steps;
    plant_rhs += res.stats.rhs_evals;
    q.swap(q_next);
    qd.swap(qd_next);
  }
  track(static_cast<double>(steps) * dt);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  if (csv) std::fclose(csv);

  // ---- report ----
  std::vector<double> sorted = step_time;
  std::sort(sorted.begin(), sorted.end());
  double mean = 0.0;
  for (double s : step_time) mean += s;
  mean /= static_cast<double>(steps);
  const double median = sorted[sorted.size() / 2];
  const double p99 = sorted[std::min(sorted.size() - 1, sorted.size() * 99 / 100)];
  const double worst = sorted.back();
  const double rms = std::sqrt(sum_sq / static_cast<double>(n_err));
  const long overruns = static_cast<long>(
      sorted.end() - std::upper_bound(sorted.begin(), sorted.end(), dt));

  std::printf("exodyn %s — computed-torque tracking, three-link leg (thigh, shank, foot)\n",
              EXODYN_VERSION_STRING);
  std::printf("  control: %s law at %.0f Hz, omega_n = %g rad/s (Kp = %g, Kd = %g), "
              "controller mass error %+g%%\n",
              opt.law == Law::Exact ? "exact (partial feedback linearization)" : "rigid-length",
              opt.rate, opt.omega_n, kp, kd, 100.0 * opt.mass_error);
  std::printf("  plant:   exodyn::sim::Simulator (BDF, rtol %g), elastic lengths k = 1e5 N/m, "
              "%ld control steps over %g s\n",
              exodyn::sim::SimulationOptions{}.rtol, steps, opt.duration);
  std::printf("tracking error (6 angles, sampled at each control step):\n");
  std::printf("  RMS %.3e rad, max %.3e rad (bounds: RMS %.1e, max %.1e)\n", rms, max_err,
              opt.rms_error_bound, opt.max_error_bound);
  std::printf("  max per angle [rad]: phi %.2e %.2e %.2e   psi %.2e %.2e %.2e\n", max_err_coord[0],
              max_err_coord[1], max_err_coord[2], max_err_coord[3], max_err_coord[4],
              max_err_coord[5]);
  std::printf("  max |tau| [N m]:     phi %.3g %.3g %.3g   psi %.3g %.3g %.3g\n", max_tau[0],
              max_tau[1], max_tau[2], max_tau[3], max_tau[4], max_tau[5]);
  std::printf("  max |l - l0| [mm]:   %.3f %.3f %.3f\n", 1e3 * max_dl[0], 1e3 * max_dl[1],
              1e3 * max_dl[2]);
  std::printf("controller time per step (inverse dynamics%s and control law):\n",
              opt.law == Law::Exact ? ", mass matrix, 3x3 solve" : "");
  std::printf("  mean %.3f us, median %.3f us, p99 %.3f us, worst %.3f us; %ld of %ld steps over "
              "the %.0f us period\n",
              1e6 * mean, 1e6 * median, 1e6 * p99, 1e6 * worst, overruns, steps, 1e6 * dt);
  std::printf("  heap allocations in the control loop: %s\n",
              alloc_steps == 0 ? "none" : "FOUND");
  std::printf("plant: %ld CVODE steps, %ld right-hand sides; wall time %.2f s in all\n",
              plant_steps, plant_rhs, wall);

  if (alloc_steps != 0) {
    std::printf("FAIL: %ld control steps allocated heap memory\n", alloc_steps);
    return 4;
  }
  if (!(rms <= opt.rms_error_bound) || !(max_err <= opt.max_error_bound)) {
    std::printf("FAIL: the tracking error exceeds its bound\n");
    return 1;
  }
  std::printf("PASS\n");
  return 0;
}
