// exodyn benchmarks — shared models, deterministic random states and build context.
//
// Everything here is deterministic across runs and platforms: the random numbers come from
// SplitMix64 (not <random>'s distributions, whose output is implementation-defined).
#pragma once

#include <benchmark/benchmark.h>

#include <Eigen/Core>

#include <cmath>
#include <cstdint>
#include <string>

#include "exodyn/model.hpp"

#ifndef EXODYN_BENCH_BUILD_TYPE
#define EXODYN_BENCH_BUILD_TYPE "unknown"
#endif
#ifndef EXODYN_BENCH_CXX_FLAGS
#define EXODYN_BENCH_CXX_FLAGS "unknown"
#endif

namespace exodyn_bench {

constexpr double kPi = 3.14159265358979323846;

/// SplitMix64 (Steele, Lea, Flood 2014): tiny, fast, identical everywhere.
class Rng {
 public:
  explicit Rng(std::uint64_t seed) : s_(seed) {}
  std::uint64_t next() {
    std::uint64_t z = (s_ += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  /// Uniform in [a, b) with 53 random bits.
  double uniform(double a, double b) {
    return a + (b - a) * (static_cast<double>(next() >> 11) * (1.0 / 9007199254740992.0));
  }

 private:
  std::uint64_t s_;
};

/// A rod with the transverse inertia of a thin uniform bar, m l² / 12.
inline exodyn::Link rod(const std::string& name, int parent, double mass, double length,
                        double com_ratio, double stiffness, double damping) {
  exodyn::Link L;
  L.name = name;
  L.parent = parent;
  L.mass = mass;
  L.rest_length = length;
  L.com_ratio = com_ratio;
  L.inertia = mass * length * length / 12.0;
  L.stiffness = stiffness;
  L.damping = damping;
  return L;
}

/// A serial chain of n links with random (seeded) but plausible parameters.
inline exodyn::Model makeChain(int n, std::uint64_t seed = 42) {
  Rng rng(seed);
  exodyn::Model m;
  for (int i = 0; i < n; ++i)
    m.addLink(rod("link" + std::to_string(i + 1), i - 1, rng.uniform(0.5, 5.0),
                  rng.uniform(0.2, 0.5), rng.uniform(0.3, 0.6), rng.uniform(1e4, 1e5),
                  rng.uniform(5.0, 50.0)));
  return m;
}

/// The 12-link tree: a pelvis hanging from O, two legs of three (thigh, shank, foot) and the
/// torso at the pelvis' distal end, two arms of two (upper arm, forearm) at the torso's.
/// Parents written out (0-based; -1 = O). Adult masses and lengths, rods of m l² / 12.
struct TreeLinkSpec {
  const char* name;
  int parent;
  double mass, length, com_ratio;
};
inline constexpr TreeLinkSpec kTree12[12] = {
    {"pelvis", -1, 11.0, 0.10, 0.50},     // 0
    {"l_thigh", 0, 7.0, 0.45, 0.43},      // 1
    {"l_shank", 1, 3.5, 0.43, 0.43},      // 2
    {"l_foot", 2, 1.2, 0.25, 0.43},       // 3
    {"r_thigh", 0, 7.0, 0.45, 0.43},      // 4
    {"r_shank", 4, 3.5, 0.43, 0.43},      // 5
    {"r_foot", 5, 1.2, 0.25, 0.43},       // 6
    {"torso", 0, 30.0, 0.50, 0.50},       // 7
    {"l_upper_arm", 7, 2.0, 0.30, 0.44},  // 8
    {"l_forearm", 8, 1.6, 0.28, 0.43},    // 9
    {"r_upper_arm", 7, 2.0, 0.30, 0.44},  // 10
    {"r_forearm", 10, 1.6, 0.28, 0.43},   // 11
};

inline exodyn::Model makeTree12(double stiffness = 1e5, double damping = 50.0) {
  exodyn::Model m;
  for (const TreeLinkSpec& s : kTree12)
    m.addLink(rod(s.name, s.parent, s.mass, s.length, s.com_ratio, stiffness, damping));
  return m;
}

/// A random but deterministic state: φ ∈ [−π, π), |ψ| < 1.2 (away from the chart's poles),
/// l within ±5 % of l0, rates and accelerations in [−1, 1), forces in [−5, 5).
struct State {
  Eigen::VectorXd q, qd, qdd, Q;
};

inline State randomState(const exodyn::Model& m, std::uint64_t seed = 7) {
  Rng rng(seed);
  const int n = m.nlinks();
  State s;
  s.q.resize(3 * n);
  s.qd.resize(3 * n);
  s.qdd.resize(3 * n);
  s.Q.resize(3 * n);
  for (int i = 0; i < n; ++i) {
    s.q[m.idxPhi(i)] = rng.uniform(-kPi, kPi);
    s.q[m.idxPsi(i)] = rng.uniform(-1.2, 1.2);
    s.q[m.idxLength(i)] = m.link(i).rest_length * rng.uniform(0.95, 1.05);
  }
  for (int k = 0; k < 3 * n; ++k) {
    s.qd[k] = rng.uniform(-1.0, 1.0);
    s.qdd[k] = rng.uniform(-1.0, 1.0);
    s.Q[k] = rng.uniform(-5.0, 5.0);
  }
  return s;
}

/// Build facts printed in the benchmark's context header (and in --benchmark_out JSON).
inline void addBuildContext() {
  benchmark::AddCustomContext("exodyn_build_type", EXODYN_BENCH_BUILD_TYPE);
  benchmark::AddCustomContext("exodyn_cxx_flags", EXODYN_BENCH_CXX_FLAGS);
#if defined(__clang__)
  benchmark::AddCustomContext("compiler", std::string("clang ") + __clang_version__);
#elif defined(__GNUC__)
  benchmark::AddCustomContext("compiler", std::string("g++ ") + __VERSION__);
#endif
  benchmark::AddCustomContext("eigen", std::to_string(EIGEN_WORLD_VERSION) + "." +
                                           std::to_string(EIGEN_MAJOR_VERSION) + "." +
                                           std::to_string(EIGEN_MINOR_VERSION) +
                                           " (SIMD: " + Eigen::SimdInstructionSetsInUse() + ")");
}

/// The end of every benchmark's main(): the build facts, Google Benchmark's own arguments
/// (an unknown one is an error: exit 1), then the registered benchmarks.
inline int runBenchmarks(int argc, char** argv) {
  addBuildContext();
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}

}  // namespace exodyn_bench
