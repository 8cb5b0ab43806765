// exosim sweep's benchmark (docs/sweep.md, "Performance"): not Google Benchmark, as each figure
// is a whole study, measured side by side in one process.
//
//   exodyn_bench_sweep [--rounds R] [--runs N] [--memory N] [--brief]
//
//   throughput  a study of N (200) three-link runs (examples/three_link.yaml, 3 s each) with
//               exosim sweep's engine on 1 and on 2 threads, alternately, R (3) rounds: the best
//               wall time of each and their ratio (target >= 1.8 on 2 free cores)
//   overhead    the whole sweep on one thread (expansion, each run's config made from the parsed
//               base config and its overrides, metrics, the journal, the table) against the same
//               N runs done directly, in the same rounds: (a) simulated only (configs loaded
//               beforehand, makeSimulator, simulateRows): the sweep's extra time per run as a share
//               of the simulation, the measure (target <= 5 %); and (b) as N times
//               `exosim run --set ...` would do them (each config parsed from its text with its
//               overrides, then simulated), in wall and CPU time
//   memory      (M > 0) a study of M (10,000) one-link runs in a child process on 2 threads, and one of
//               M/10: their peak RSS (getrusage), which stays bounded (a row is ~0.3 kB)
// --brief: N = 20, R = 1, M = 200 (the CTest test bench.exodyn_bench_sweep).
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include <sys/resource.h>
#include <time.h>
#include <sys/wait.h>
#include <unistd.h>

#include "config.hpp"
#include "run_core.hpp"
#include "sweep_run.hpp"
#include "sweep_study.hpp"


namespace {

using Clock = std::chrono::steady_clock;
double seconds(Clock::time_point a) { return std::chrono::duration<double>(Clock::now() - a).count(); }
double cpuSeconds() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return u.ru_utime.tv_sec + u.ru_stime.tv_sec + 1e-6 * (u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

double threadCpuSeconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

[[noreturn]] void die(const std::string& msg) {
  std::cerr << "exodyn_bench_sweep: " << msg << "\n";
  std::exit(1);
}

std::string workDir() {
  const char* t = std::getenv("TMPDIR");
  return std::string(t && *t ? t : "/tmp") + "/exodyn_bench_sweep_" + std::to_string(::getpid());
}

struct Loaded {
  exosim::SweepRunner runner;
  std::vector<exosim::DesignPoint> points;
};

Loaded load(const std::string& path, const std::string& text) {
  std::ofstream(path) << text;
  exosim::StudyLoad s = exosim::loadStudy(text, path);
  if (!s.study) die("the study: " + s.diagnostics.lines().front());
  int rc = 0;
  std::optional<exosim::SweepRunner> r = exosim::SweepRunner::make(*s.study, s.diagnostics, &rc);
  if (!r) die("the study: " + s.diagnostics.lines().front());
  return Loaded{std::move(*r), exosim::expandDesign(*s.study)};
}

double sweepOnce(const Loaded& l, const std::string& dir, int threads, exosim::SweepProgress* p = nullptr) {
  std::system(("rm -rf '" + dir + "'").c_str());
  exosim::SweepOptions o;
  o.dir = dir;
  o.threads = threads;
  const auto t0 = Clock::now();
  const exosim::SweepResult r = exosim::runSweep(l.runner, l.points, o);
  const double t = seconds(t0);
  if (r.exit_code != 0) die(r.error);
  if (r.progress.failed) die(std::to_string(r.progress.failed) + " runs failed");
  if (p) *p = r.progress;
  return t;
}

long peakRssKb() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return u.ru_maxrss;
}

/// The memory study in this process (the child): prints its peak RSS in kB.
int memoryChild(const std::string& dir, long runs) {
  const std::string study = "config: " EXODYN_SOURCE_DIR "/examples/one_link.yaml\n"
                            "set: {simulation.t_end: 0.2}\n"
                            "parameters:\n  - {path: \"links[0].mass\", distribution: {type: uniform, low: 0.5, high: 2}}\n"
                            "  - {path: \"links[0].stiffness\", distribution: {type: log-uniform, low: 1.0e3, high: 1.0e5}}\n"
                            "design: {type: random, samples: " + std::to_string(runs) + ", seed: 1}\n";
  std::system(("mkdir -p '" + dir + "'").c_str());
  const Loaded l = load(dir + "/memory.yaml", study);
  exosim::SweepProgress p;
  const double t = sweepOnce(l, dir + "/memory_out", 2, &p);
  std::printf("%ld %ld %.3f\n", peakRssKb(), p.done, t);
  return 0;
}

struct ChildResult {
  long rss_kb = 0, done = 0;
  double wall = 0;
};

ChildResult spawnMemory(const std::string& self, const std::string& dir, long runs) {
  const std::string out = dir + "/memory_" + std::to_string(runs) + ".txt";
  const std::string cmd = "'" + self + "' --memory-child " + std::to_string(runs) + " '" + dir + "' > '" + out + "'";
  if (std::system(cmd.c_str()) != 0) die("the memory child failed: " + cmd);
  ChildResult r;
  std::ifstream(out) >> r.rss_kb >> r.done >> r.wall;
  return r;
}

}  // namespace

int main(int argc, char** argv) {
  int rounds = 3;
  long runs = 200, memory = 10000;
  bool brief = false;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto next = [&]() -> std::string {
      if (i + 1 >= argc) die(a + " needs a value");
      return argv[++i];
    };
    if (a == "--memory-child") {
      const long n = std::atol(next().c_str());
      return memoryChild(next(), n);
    }
    if (a == "--rounds") rounds = std::atoi(next().c_str());
    else if (a == "--runs") runs = std::atol(next().c_str());
    else if (a == "--memory") memory = std::atol(next().c_str());
    else if (a == "--brief") brief = true;
    else die("unknown argument " + a + " (--rounds R, --runs N, --memory M, --brief)");
  }
  if (brief) {
    rounds = 1;
    runs = 20;
    memory = 200;
  }
  const std::string dir = workDir();
  std::system(("mkdir -p '" + dir + "'").c_str());
  const std::string study = "config: " EXODYN_SOURCE_DIR "/examples/three_link.yaml\n"
                            "parameters:\n  - {path: \"links[0].mass\", range: {from: 6, to: 10, steps: " +
                            std::to_string(runs) + "}}\n";
  const Loaded l = load(dir + "/three_link.yaml", study);
  std::printf("exodyn_bench_sweep: %ld three-link runs (examples/three_link.yaml, t_end 3 s), %d rounds, "
              "%u hardware threads\n", runs, rounds, std::thread::hardware_concurrency());

  // Direct runs: the configs loaded before the clock starts.
  std::vector<exosim::Config> configs;
  for (const exosim::DesignPoint& p : l.points) {
    exosim::Diagnostics d;
    std::optional<exosim::Config> c = l.runner.config(p, d);
    if (!c) die("a config was refused");
    configs.push_back(std::move(*c));
  }
  std::string base_text, error;
  if (!exosim::readTextFile(l.runner.study().config, &base_text, &error)) die(error);
  auto simulate = [](const exosim::Config& c) {
    exodyn::sim::Simulator sim = exosim::makeSimulator(c);
    const auto res = exosim::simulateRows(sim, c.q, c.qd, [](const std::vector<double>&, double) { return true; });
    if (!res.ok()) die("a direct run failed: " + res.message);
  };
  double best1 = 1e300, best2 = 1e300, bestDirect = 1e300, cpu1 = 0, cpu2 = 0, cpuDirect = 1e300, cpuJ1 = 1e300;
  double bestRun = 1e300, cpuRun = 1e300;
  for (int r = 0; r < rounds; ++r) {
    const auto round0 = Clock::now();
    auto t0 = Clock::now();
    double c0 = cpuSeconds();
    for (const exosim::Config& c : configs) simulate(c);
    bestDirect = std::min(bestDirect, seconds(t0));
    cpuDirect = std::min(cpuDirect, cpuSeconds() - c0);
    // As exosim run --set would: each config parsed from the text with its overrides.
    t0 = Clock::now();
    c0 = cpuSeconds();
    for (const exosim::DesignPoint& p : l.points) {
      exosim::LoadOptions o;
      o.overrides = exosim::pointOverrides(l.runner.study(), p);
      const exosim::LoadResult c = exosim::loadConfig(base_text, l.runner.study().config, o);
      if (!c.ok()) die("a config was refused");
      simulate(*c.config);
    }
    const double tRun = seconds(t0);
    bestRun = std::min(bestRun, tRun);
    cpuRun = std::min(cpuRun, cpuSeconds() - c0);
    c0 = cpuSeconds();
    const double t1 = sweepOnce(l, dir + "/out", 1);
    cpuJ1 = std::min(cpuJ1, cpuSeconds() - c0);
    if (t1 < best1) {
      best1 = t1;
      cpu1 = cpuSeconds() - c0;
    }
    c0 = cpuSeconds();
    const double t2 = sweepOnce(l, dir + "/out", 2);
    if (t2 < best2) {
      best2 = t2;
      cpu2 = cpuSeconds() - c0;
    }
    std::printf("  round %d: direct %.3f s, as exosim run %.3f s, sweep -j1 %.3f s, sweep -j2 %.3f s\n", r + 1,
                seconds(round0) - tRun - t1 - t2, tRun, t1, t2);
  }
  std::printf("throughput: -j1 %.3f s (CPU %.3f s), -j2 %.3f s (CPU %.3f s): speed-up %.2fx (target >= 1.8)\n",
              best1, cpu1, best2, cpu2, best1 / best2);
  // The extra time of the sweep on one thread, in wall time and in CPU time (the latter is what
  // a shared machine does not distort: the best of the rounds of each).
  const double per_run = bestDirect / static_cast<double>(runs);
  const double overhead = (best1 - bestDirect) / static_cast<double>(runs);
  const double cpu_per_run = cpuDirect / static_cast<double>(runs);
  const double cpu_overhead = (cpuJ1 - cpuDirect) / static_cast<double>(runs);
  std::printf("overhead (a) against the simulation: direct %.3f s (%.3f ms a run), sweep -j1 %.3f s: %.3f ms a run, "
              "%.2f %% of the run time; CPU time: direct %.3f s, sweep -j1 %.3f s: %.3f ms a run, %.2f %% (target <= 5 %%)\n",
              bestDirect, 1e3 * per_run, best1, 1e3 * overhead, 100 * overhead / per_run, cpuDirect, cpuJ1,
              1e3 * cpu_overhead, 100 * cpu_overhead / cpu_per_run);
  const double run_per_run = bestRun / static_cast<double>(runs);
  std::printf("overhead (b) against exosim run --set: %.3f s (%.3f ms a run; CPU %.3f s), sweep -j1: %+.3f ms a run, "
              "%+.2f %%; CPU time %+.3f ms a run, %+.2f %%\n",
              bestRun, 1e3 * run_per_run, cpuRun, 1e3 * (best1 - bestRun) / runs, 100 * (best1 - bestRun) / bestRun,
              1e3 * (cpuJ1 - cpuRun) / runs, 100 * (cpuJ1 - cpuRun) / cpuRun);

  // The same three, interleaved run by run on this thread (CPU time of the thread), so that a
  // shared machine's load falls on each alike: the simulation alone, as exosim run --set
  // (parse + load + simulate), and the sweep's run with its row (the config from the parsed
  // tree and the overrides, the simulation, the metrics, the row's text).
  double cpuSim = 0, cpuAsRun = 0, cpuSweepRun = 0;
  for (int r = 0; r < rounds; ++r)
    for (std::size_t k = 0; k < l.points.size(); ++k) {
      const exosim::DesignPoint& p = l.points[k];
      double c0 = threadCpuSeconds();
      simulate(configs[k]);
      cpuSim += threadCpuSeconds() - c0;
      c0 = threadCpuSeconds();
      exosim::LoadOptions o;
      o.overrides = exosim::pointOverrides(l.runner.study(), p);
      const exosim::LoadResult c = exosim::loadConfig(base_text, l.runner.study().config, o);
      if (!c.ok()) die("a config was refused");
      simulate(*c.config);
      cpuAsRun += threadCpuSeconds() - c0;
      c0 = threadCpuSeconds();
      const exosim::SweepOutcome out = l.runner.run(p);
      const std::string row = l.runner.row(p, out);
      cpuSweepRun += threadCpuSeconds() - c0;
      if (out.status != "completed" || row.empty()) die("a sweep run failed: " + out.message);
    }
  const double n_int = static_cast<double>(rounds) * static_cast<double>(runs);
  std::printf("interleaved, CPU time a run: simulation %.3f ms, as exosim run --set %.3f ms, the sweep's run %.3f ms: "
              "the sweep's extra %.3f ms, %.2f %% of the simulation (target <= 5 %%); %+.2f %% against exosim run --set\n",
              1e3 * cpuSim / n_int, 1e3 * cpuAsRun / n_int, 1e3 * cpuSweepRun / n_int, 1e3 * (cpuSweepRun - cpuSim) / n_int,
              100 * (cpuSweepRun - cpuSim) / cpuSim, 100 * (cpuSweepRun - cpuAsRun) / cpuAsRun);
  // Of it, each run's config: made from the parsed tree (the sweep) or parsed from the text.
  const exosim::ParsedConfig parsed(base_text, l.runner.study().config);
  double cpuFromTree = 0, cpuFromText = 0;
  for (int r = 0; r < 10; ++r)
    for (const exosim::DesignPoint& p : l.points) {
      exosim::LoadOptions o;
      o.overrides = exosim::pointOverrides(l.runner.study(), p);
      double c0 = threadCpuSeconds();
      if (!exosim::loadConfig(parsed, o).ok()) die("a config was refused");
      cpuFromTree += threadCpuSeconds() - c0;
      c0 = threadCpuSeconds();
      if (!exosim::loadConfig(base_text, l.runner.study().config, o).ok()) die("a config was refused");
      cpuFromText += threadCpuSeconds() - c0;
    }
  std::printf("a run's config (CPU): from the parsed tree %.3f ms, parsed from its text %.3f ms\n",
              1e3 * cpuFromTree / (10.0 * runs), 1e3 * cpuFromText / (10.0 * runs));
  std::printf("the engine's bookkeeping (journal, table, thread): sweep -j1 CPU %.3f s less %d runs' %.3f s: %+.3f ms a run\n",
              cpuJ1, static_cast<int>(runs), cpuSweepRun / rounds, 1e3 * (cpuJ1 - cpuSweepRun / rounds) / runs);

  if (memory <= 0) return 0;
  const ChildResult small = spawnMemory(argv[0], dir, memory / 10), big = spawnMemory(argv[0], dir, memory);
  if (big.done != memory) die("the memory study recorded " + std::to_string(big.done) + " of " + std::to_string(memory));
  std::printf("memory: %ld one-link runs (t_end 0.2 s, 2 threads) in %.2f s: peak RSS %.1f MB; %ld runs: %.1f MB\n",
              big.done, big.wall, big.rss_kb / 1024.0, small.done, small.rss_kb / 1024.0);
  std::system(("rm -rf '" + dir + "'").c_str());
  return 0;
}
