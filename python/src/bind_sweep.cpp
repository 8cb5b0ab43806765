// exodyn's Python module: design studies (docs/sweep.md), by exosim sweep's own code
// (src/cli/sweep_study.hpp, sweep_run.hpp): the study loaded and checked, its design points
// and ids, one point's row (for the tasks exodyn.sweep sends to a Dask cluster), and the
// whole sweep on exosim's thread pool with its journal and table.
#include <nanobind/stl/optional.h>
#include <nanobind/stl/pair.h>
#include <nanobind/stl/string.h>
#include <nanobind/stl/tuple.h>
#include <nanobind/stl/unique_ptr.h>
#include <nanobind/stl/vector.h>

#include <atomic>
#include <chrono>
#include <csignal>
#include <memory>
#include <optional>
#include <string>
#include <thread>
#include <tuple>
#include <vector>

#include "common.hpp"
#include "config_args.hpp"
#include "sweep_run.hpp"
#include "sweep_study.hpp"

namespace exodyn_py {

namespace {

using DiagTuple = std::tuple<std::string, int, int, std::string, std::string, std::string>;

/// A loaded, checked study with its design points.
struct PyStudy {
  std::optional<exosim::SweepRunner> runner;
  std::vector<exosim::DesignPoint> points;
  long duplicates = 0;
};

std::vector<DiagTuple> tuples(const exosim::Diagnostics& diag) {
  std::vector<DiagTuple> out;
  for (const exosim::Diagnostic& d : diag.sorted())
    out.emplace_back(d.file.empty() ? diag.source() : d.file, d.mark.line, d.mark.column, d.path, d.message,
                     exosim::formatDiagnostic(diag.source(), d));
  return out;
}

const exosim::DesignPoint& pointAt(const PyStudy& s, long index) {
  if (index < 0 || index >= static_cast<long>(s.points.size()))
    throw nb::index_error(("no run with index " + std::to_string(index)).c_str());
  return s.points[static_cast<std::size_t>(index)];
}

}  // namespace

void bindSweep(nb::module_& m) {
  nb::class_<PyStudy>(m, "_Study", "A loaded exosim study (exodyn.sweep).")
      .def_prop_ro("header", [](const PyStudy& s) { return s.runner->header(); })
      .def_prop_ro("size", [](const PyStudy& s) { return s.points.size(); })
      .def_prop_ro("duplicates", [](const PyStudy& s) { return s.duplicates; })
      .def_prop_ro("config", [](const PyStudy& s) { return s.runner->study().config; })
      .def(
          "points",
          [](const PyStudy& s, long k, long n) {
            const exosim::Shard shard{k, n};
            std::vector<std::tuple<long, std::string, std::vector<std::string>>> out;
            for (const exosim::DesignPoint& p : s.points) {
              if (!shard.contains(p.id)) continue;
              std::vector<std::string> cells;
              for (const exosim::StudyValue& v : p.values) cells.push_back(v.cell);
              out.emplace_back(p.index, p.id, std::move(cells));
            }
            return out;
          },
          nb::arg("k") = 1, nb::arg("n") = 1, "(index, id, value cells) of the points in shard k of n")
      .def(
          "overrides",
          [](const PyStudy& s, long index) { return exosim::pointOverrides(s.runner->study(), pointAt(s, index)); },
          nb::arg("index"))
      .def(
          "run_rows",
          [](const PyStudy& s, const std::vector<long>& indexes) {
            for (long i : indexes) pointAt(s, i);
            std::vector<std::pair<long, std::string>> out;
            nb::gil_scoped_release release;
            for (long i : indexes) {
              const exosim::DesignPoint& p = s.points[static_cast<std::size_t>(i)];
              out.emplace_back(i, s.runner->row(p, s.runner->run(p)));
            }
            return out;
          },
          nb::arg("indexes"), "runs these points, one after the other; (index, table row) each")
      .def(
          "effective_yaml",
          [](const PyStudy& s, long index) {
            exosim::Diagnostics diag;
            const std::optional<exosim::Config> cfg = s.runner->config(pointAt(s, index), diag);
            if (!cfg) throw nb::value_error(("the config refuses these values:\n" + [&] {
                                               std::string t;
                                               for (const std::string& l : diag.lines()) t += l + "\n";
                                               return t;
                                             }()).c_str());
            return exosim::effectiveConfigYaml(*cfg);
          },
          nb::arg("index"));

  m.def(
      "_load_study",
      [](const std::string& path) {
        std::string text, error;
        std::unique_ptr<PyStudy> out;
        if (!exosim::readStudyFile(path, &text, &error))  // exosim sweep's size cap: exit 4
          return std::make_tuple(std::move(out), std::vector<DiagTuple>{DiagTuple{path, 0, 0, "", error, error}}, 4);
        exosim::StudyLoad loaded = exosim::loadStudy(text, path);
        int rc = 2;
        if (loaded.study) {
          std::optional<exosim::SweepRunner> runner = exosim::SweepRunner::make(*loaded.study, loaded.diagnostics, &rc);
          if (runner) {
            out = std::make_unique<PyStudy>();
            out->points = exosim::expandDesign(*loaded.study, &out->duplicates);
            out->runner = std::move(runner);
          }
        }
        return std::make_tuple(std::move(out), tuples(loaded.diagnostics), out ? 0 : rc);
      },
      nb::arg("path"));

  m.def(
      "_sweep",
      [](const PyStudy& s, const std::string& dir, int threads, long k, long n, bool resume, bool save_trajectories) {
        volatile std::sig_atomic_t drain = 0, abort = 0;
        exosim::SweepOptions options;
        options.dir = dir;
        options.threads = threads;
        options.shard = exosim::Shard{k, n};
        options.resume = resume;
        options.save_trajectories = save_trajectories;
        options.drain = &drain;
        options.abort = &abort;
        exosim::SweepResult res;
        std::atomic<bool> finished{false};
        bool interrupted = false;
        {
          nb::gil_scoped_release release;
          std::thread worker([&] {
            res = exosim::runSweep(*s.runner, s.points, options);
            finished = true;
          });
          // Ctrl-C: no further run starts (exosim sweep's first SIGINT), then KeyboardInterrupt.
          while (!finished) {
            std::this_thread::sleep_for(std::chrono::milliseconds(50));
            nb::gil_scoped_acquire gil;
            if (!interrupted && PyErr_CheckSignals() != 0) {
              PyErr_Clear();
              interrupted = true;
              drain = SIGINT;
            }
          }
          worker.join();
        }
        if (interrupted) {  // the table of the runs so far is written: exodyn.sweep(..., resume=True) continues
          PyErr_SetNone(PyExc_KeyboardInterrupt);
          throw nb::python_error();
        }
        return std::make_tuple(res.exit_code, res.error, res.progress.done, res.progress.failed, res.progress.skipped,
                               res.interrupted, res.table);
      },
      nb::arg("study"), nb::arg("dir"), nb::arg("threads"), nb::arg("k"), nb::arg("n"), nb::arg("resume"),
      nb::arg("save_trajectories"));
}

}  // namespace exodyn_py
