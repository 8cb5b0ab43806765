// exodyn — time signals and per-link inputs of a simulation (docs/simulation.md §2).
//
// Header-only, Eigen only: controllers may use the signals too. Evaluation never allocates.
#pragma once

#include <Eigen/Dense>

#include <cmath>
#include <memory>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace exodyn {

/// A sampled function of time, interpolated linearly or by a cubic spline, optionally
/// periodic (docs/simulation.md §2.2). Immutable after construction.
class Table {
 public:
  enum class Interpolation { Linear, Cubic };

  /// `t` strictly increasing, at least 2 samples. A periodic table repeats with period
  /// t.back() − t.front() and needs v.front() == v.back(); its spline is periodic too
  /// (C² across the wrap). A non-periodic table holds its end values outside [t0, tN].
  Table(std::vector<double> t, std::vector<double> v, Interpolation interp, bool periodic)
      : t_(std::move(t)), v_(std::move(v)), interp_(interp), periodic_(periodic) {
    const std::size_t n = t_.size();
    if (n < 2 || v_.size() != n) throw std::invalid_argument("a table needs at least 2 (time, value) rows");
    for (std::size_t k = 0; k < n; ++k) {
      if (!std::isfinite(t_[k]) || !std::isfinite(v_[k]))
        throw std::invalid_argument("table row " + std::to_string(k + 1) + ": non-finite number");
      if (k > 0 && !(t_[k] > t_[k - 1]))
        throw std::invalid_argument("table row " + std::to_string(k + 1) +
                                    ": times must increase strictly");
    }
    if (periodic_ && std::abs(v_.front() - v_.back()) > 1e-12 * (1.0 + std::abs(v_.front())))
      throw std::invalid_argument("a periodic table must end on its first value");
    m_.assign(n, 0.0);
    if (interp_ == Interpolation::Cubic) computeSpline();
  }

  double period() const { return t_.back() - t_.front(); }
  bool periodic() const { return periodic_; }
  Interpolation interpolation() const { return interp_; }
  const std::vector<double>& times() const { return t_; }
  const std::vector<double>& values() const { return v_; }

  /// Value and its first two time derivatives at t.
  void eval(double t, double& value, double& rate, double& accel) const {
    if (periodic_) {
      const double P = period();
      t = t_.front() + (t - t_.front()) - P * std::floor((t - t_.front()) / P);
    } else if (t <= t_.front() || t >= t_.back()) {  // hold the end value
      value = t <= t_.front() ? v_.front() : v_.back();
      rate = accel = 0.0;
      return;
    }
    // Interval k with t_k <= t < t_{k+1} (binary search).
    std::size_t lo = 0, hi = t_.size() - 1;
    while (hi - lo > 1) {
      const std::size_t mid = (lo + hi) / 2;
      (t_[mid] <= t ? lo : hi) = mid;
    }
    const double h = t_[hi] - t_[lo], a = (t_[hi] - t) / h, b = (t - t_[lo]) / h;
    if (interp_ == Interpolation::Linear) {
      value = a * v_[lo] + b * v_[hi];
      rate = (v_[hi] - v_[lo]) / h;
      accel = 0.0;
      return;
    }
    // Cubic spline with second derivatives m_k at the knots.
    value = a * v_[lo] + b * v_[hi] + ((a * a * a - a) * m_[lo] + (b * b * b - b) * m_[hi]) * h * h / 6.0;
    rate = (v_[hi] - v_[lo]) / h + ((1.0 - 3.0 * a * a) * m_[lo] + (3.0 * b * b - 1.0) * m_[hi]) * h / 6.0;
    accel = a * m_[lo] + b * m_[hi];
  }

 private:
  /// Knot second derivatives m_k: natural end conditions (m = 0 at both ends), or periodic
  /// (m and the first derivative continuous across the wrap). The continuity of the first
  /// derivative at knot i gives  h_{i-1}/6 m_{i-1} + (h_{i-1}+h_i)/3 m_i + h_i/6 m_{i+1}
  ///   = (v_{i+1}-v_i)/h_i - (v_i-v_{i-1})/h_{i-1}  (docs/simulation.md §2.2): tridiagonal,
  /// cyclic when periodic. Solved in O(n) time and memory (Thomas algorithm; the cyclic
  /// corners by Sherman–Morrison); the system is strictly diagonally dominant, so no
  /// pivoting is needed. Setup only.
  void computeSpline() {
    const int n = static_cast<int>(t_.size());
    const int k = periodic_ ? n - 1 : n - 2;  // unknowns: periodic m_0..m_{n-2} (m_{n-1} = m_0);
                                              // natural m_1..m_{n-2}
    if (k <= 0) return;                       // natural with 2 knots: a straight line
    const int off = periodic_ ? 0 : 1;        // unknown j is knot j + off
    auto h = [&](int i) {                     // interval i (wrapping when periodic)
      i = (i % (n - 1) + (n - 1)) % (n - 1);
      return t_[i + 1] - t_[i];
    };
    auto dv = [&](int i) {
      i = (i % (n - 1) + (n - 1)) % (n - 1);
      return (v_[i + 1] - v_[i]) / (t_[i + 1] - t_[i]);
    };
    std::vector<double> a(k), b(k), c(k), r(k);  // sub-, main, super-diagonal, right side
    for (int j = 0; j < k; ++j) {
      const int i = j + off;
      a[j] = h(i - 1) / 6.0;
      b[j] = (h(i - 1) + h(i)) / 3.0;
      c[j] = h(i) / 6.0;
      r[j] = dv(i) - dv(i - 1);
    }
    std::vector<double> x(k), work(k);
    if (!periodic_) {
      solveTridiagonal(a, b, c, r, x, work);  // a[0], c[k-1] multiply the m = 0 ends
      for (int j = 0; j < k; ++j) m_[j + 1] = x[j];
      return;
    }
    if (k == 1) {  // one interval: m_0 = m_1 and a zero right side
      m_[0] = m_[1] = r[0] / (a[0] + b[0] + c[0]);
      return;
    }
    if (k == 2) {  // the two corners fall on the off-diagonal
      const double p = a[0] + c[0], q = a[1] + c[1], det = b[0] * b[1] - p * q;
      m_[0] = (r[0] * b[1] - p * r[1]) / det;
      m_[1] = (b[0] * r[1] - q * r[0]) / det;
      m_[2] = m_[0];
      return;
    }
    // Cyclic: A = T + u v^T with corners A(0,k-1) = beta = a[0], A(k-1,0) = alpha = c[k-1];
    // u = (gamma, 0.., alpha), v = (1, 0.., beta/gamma), T's diagonal corrected to match.
    const double alpha = c[k - 1], beta = a[0], gamma = -b[0];
    std::vector<double> bb = b, u(k, 0.0), z(k);
    bb[0] -= gamma;
    bb[k - 1] -= alpha * beta / gamma;
    solveTridiagonal(a, bb, c, r, x, work);
    u[0] = gamma;
    u[k - 1] = alpha;
    solveTridiagonal(a, bb, c, u, z, work);
    const double fact = (x[0] + beta * x[k - 1] / gamma) / (1.0 + z[0] + beta * z[k - 1] / gamma);
    for (int j = 0; j < k; ++j) m_[j] = x[j] - fact * z[j];
    m_[n - 1] = m_[0];
  }

  /// Thomas algorithm for the tridiagonal system with sub-diagonal a (a[0] unused),
  /// diagonal b, super-diagonal c (c[k-1] unused): x = T^{-1} r.
  static void solveTridiagonal(const std::vector<double>& a, const std::vector<double>& b,
                               const std::vector<double>& c, const std::vector<double>& r,
                               std::vector<double>& x, std::vector<double>& work) {
    const std::size_t k = b.size();
    double beta = b[0];
    x[0] = r[0] / beta;
    for (std::size_t j = 1; j < k; ++j) {
      work[j] = c[j - 1] / beta;
      beta = b[j] - a[j] * work[j];
      x[j] = (r[j] - a[j] * x[j - 1]) / beta;
    }
    for (std::size_t j = k - 1; j-- > 0;) x[j] -= work[j + 1] * x[j + 1];
  }

  std::vector<double> t_, v_, m_;
  Interpolation interp_;
  bool periodic_;
};

/// A scalar function of time: constant, offset + amplitude·sin(omega·t + phase), or a table.
/// Value, rate and acceleration are exact for the constant and the sine.
struct Signal {
  enum class Kind { Constant, Sine, Table };
  Kind kind = Kind::Constant;
  double offset = 0.0;     ///< the constant's value, or the sine's offset
  double amplitude = 0.0;  ///< sine
  double omega = 0.0;      ///< sine [rad/s]
  double phase = 0.0;      ///< sine [rad]
  std::shared_ptr<const Table> table;

  static Signal constant(double c) {
    Signal s;
    s.offset = c;
    return s;
  }
  static Signal sine(double offset, double amplitude, double omega, double phase) {
    Signal s;
    s.kind = Kind::Sine;
    s.offset = offset;
    s.amplitude = amplitude;
    s.omega = omega;
    s.phase = phase;
    return s;
  }
  static Signal fromTable(std::shared_ptr<const Table> t) {
    Signal s;
    s.kind = Kind::Table;
    s.table = std::move(t);
    return s;
  }

  bool isZero() const { return kind == Kind::Constant && offset == 0.0; }

  void eval(double t, double& value, double& rate, double& accel) const {
    switch (kind) {
      case Kind::Constant:
        value = offset;
        rate = accel = 0.0;
        return;
      case Kind::Sine: {
        const double arg = omega * t + phase, s = std::sin(arg), c = std::cos(arg);
        value = offset + amplitude * s;
        rate = amplitude * omega * c;
        accel = -amplitude * omega * omega * s;
        return;
      }
      case Kind::Table:
        table->eval(t, value, rate, accel);
        return;
    }
  }
  double value(double t) const {
    double v = 0, r = 0, a = 0;
    eval(t, v, r, a);
    return v;
  }
};

/// A generalized force on one angle coordinate: an open-loop signal, or a PD motor
/// tracking a reference angle: M = kp (ref(t) − angle) + kd (ref'(t) − rate), the
/// feedback-controlled joint motor of the seed (docs/simulation.md §2.3).
struct Torque {
  enum class Kind { Signal, PD };
  Kind kind = Kind::Signal;
  exodyn::Signal signal;     ///< the torque (Kind::Signal) or the reference angle (Kind::PD)
  double kp = 0.0, kd = 0.0;  ///< PD gains [N m/rad], [N m s/rad]

  static Torque open(exodyn::Signal s) {
    Torque t;
    t.signal = std::move(s);
    return t;
  }
  static Torque pd(exodyn::Signal reference, double kp, double kd) {
    Torque t;
    t.kind = Kind::PD;
    t.signal = std::move(reference);
    t.kp = kp;
    t.kd = kd;
    return t;
  }
  bool isZero() const { return kind == Kind::Signal && signal.isZero(); }

  /// The torque at t for the angle and rate (docs/simulation.md §2.3). Generic in their
  /// scalar, so that a dual number carries ∂M/∂angle = −kp, ∂M/∂rate = −kd (the forward
  /// sensitivities of joint motors, sim/sensitivity.hpp).
  template <typename S>
  S value(double t, const S& angle, const S& rate) const {
    double v = 0, r = 0, a = 0;
    signal.eval(t, v, r, a);
    if (kind == Kind::Signal) return S(v);
    return S(kp * (S(v) - angle) + kd * (S(r) - rate));
  }
};

/// How a link's length evolves (docs/simulation.md §2.1).
enum class LengthMode {
  Elastic,     ///< l is a degree of freedom with the link's spring and damper, plus `axial_force`
  Prescribed,  ///< Δl(t) = `delta_length`(t) is imposed; spring and damper are not used
  Rigid,       ///< l = l0: no length coordinate, no spring or damper (as Prescribed with Δl = 0, faster)
};

/// Whether a link's length is imposed (prescribed or rigid): not a degree of freedom, its
/// spring and damper unused, an actuator force F_i imposing it (docs/simulation.md §2.1).
inline bool lengthImposed(LengthMode m) { return m != LengthMode::Elastic; }

/// Everything applied to one link during a simulation.
struct LinkInputs {
  Torque torque_phi, torque_psi;  ///< generalized forces M_φ, M_ψ [N m]
  LengthMode length_mode = LengthMode::Elastic;
  Signal axial_force;   ///< F_l [N] (elastic links)
  Signal delta_length;  ///< Δl(t) [m] (prescribed links)
  /// The motors of the link's joint (docs/model.md §12, T1): joint_motor[k] is the torque
  /// on axis k+1 of the joint between the link and its parent (an open-loop signal, or a PD
  /// motor on the joint angle θ_{k+1}: τ = kp (θ_ref − θ) + kd (θ̇_ref − θ̇)) [N m]. The
  /// second one of a hinge is not used.
  Torque joint_motor[2];
};

/// Per link, whether its length is imposed, prescribed or rigid (withoutPrescribedSprings'
/// flags).
inline std::vector<bool> prescribedFlags(const std::vector<LinkInputs>& inputs) {
  std::vector<bool> p;
  for (const LinkInputs& in : inputs) p.push_back(lengthImposed(in.length_mode));
  return p;
}

/// A force F(t) = (fx, fy, fz) [N] in the world frame applied at a point of a link, the
/// fraction `at` of its length from its proximal joint (1: the distal end), mapped by virtual
/// work, Q = J_pointᵀ F (docs/model.md §12, X1).
struct ExternalForce {
  int link = 0;      ///< 0-based
  double at = 1.0;   ///< in [0, 1]
  Signal force[3];   ///< the components [N], in `frame`
  /// The frame of the components, in the model's coordinates: F = frame · (force[0],
  /// force[1], force[2]). The identity (the default) for model-frame components; exosim sets
  /// the user's world under a rotated angle chart (docs/config.md, `chart`).
  Eigen::Matrix3d frame = Eigen::Matrix3d::Identity();
};

}  // namespace exodyn
