// Unit tests of the trajectory writers of `exosim run` (src/cli/output_formats.hpp) against
// the layouts written out in docs/config.md ("The trajectory formats"): the expected texts
// below are typed from that section, not produced by the code.
#include <catch2/catch.hpp>

#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include <cmath>

#include "output_formats.hpp"

using exosim::OutputFormat;

namespace {

std::string writeAll(OutputFormat format, const std::vector<std::string>& columns,
                     const std::vector<std::vector<double>>& rows) {
  const auto w = exosim::makeTrajectoryWriter(format, columns);
  std::string text, all;
  w->begin(text);
  all += text;
  text.clear();
  for (const auto& r : rows) {
    REQUIRE(r.size() == columns.size());
    w->row(r.data(), text);
    all += text;
    text.clear();
  }
  w->end(text);
  all = w->headerAtEnd() ? text + all : all + text;
  CHECK(w->rows() == static_cast<long>(rows.size()));
  return all;
}

const std::vector<std::string> kColumns{"t", "phi_1", "psi_1", "l_1", "M_phi_1"};
const std::vector<std::vector<double>> kRows{{0.0, 0.1, -1.0, 0.51, 100000.0},
                                             {0.01, -0.0, -1.25, 0.5, 6.123233995736766e-17}};

}  // namespace

TEST_CASE("output format names and extensions", "[output]") {
  CHECK(exosim::formatFromName("csv") == OutputFormat::Csv);
  CHECK(exosim::formatFromName("jsonl") == OutputFormat::JsonLines);
  CHECK(exosim::formatFromName("sto") == OutputFormat::Sto);
  CHECK_FALSE(exosim::formatFromName("json"));
  CHECK_FALSE(exosim::formatFromName("CSV"));
  for (OutputFormat f : {OutputFormat::Csv, OutputFormat::JsonLines, OutputFormat::Sto})
    CHECK(exosim::formatFromName(exosim::formatName(f)) == f);

  std::string error;
  const std::pair<const char*, OutputFormat> known[] = {
      {"-", OutputFormat::Csv},
      {"out.csv", OutputFormat::Csv},
      {"dir/OUT.CSV", OutputFormat::Csv},
      {"/dev/null", OutputFormat::Csv},  // no extension
      {"a.b/out", OutputFormat::Csv},    // the dot is the directory's
      {".hidden", OutputFormat::Csv},    // a hidden name, not an extension
      {"run.jsonl", OutputFormat::JsonLines},
      {"run.NDJSON", OutputFormat::JsonLines},
      {"run.sto", OutputFormat::Sto},
      {"x/run.mot", OutputFormat::Sto},
  };
  for (const auto& [path, format] : known) {
    INFO(path);
    CHECK(exosim::formatFromPath(path, &error) == format);
  }
  CHECK_FALSE(exosim::formatFromPath("run.json", &error));
  CHECK(error ==
        "cannot tell the output format from the extension '.json' of 'run.json' (.csv, .jsonl, .ndjson, "
        ".sto, .mot); give --format csv, jsonl or sto");
  CHECK_FALSE(exosim::formatFromPath("out.csv.gz", &error));
  CHECK_FALSE(exosim::formatFromPath("out.", &error));
}

TEST_CASE("CSV: a header row, then one row per sample", "[output]") {
  CHECK(writeAll(OutputFormat::Csv, kColumns, kRows) ==
        "t,phi_1,psi_1,l_1,M_phi_1\n"
        "0,0.1,-1,0.51,1e+05\n"
        "0.01,-0,-1.25,0.5,6.123233995736766e-17\n");
  CHECK(writeAll(OutputFormat::Csv, kColumns, {}) == "t,phi_1,psi_1,l_1,M_phi_1\n");
}

TEST_CASE("JSON Lines: one object per sample, the CSV's names, null for non-finite", "[output]") {
  CHECK(writeAll(OutputFormat::JsonLines, kColumns, kRows) ==
        "{\"t\":0,\"phi_1\":0.1,\"psi_1\":-1,\"l_1\":0.51,\"M_phi_1\":1e+05}\n"
        "{\"t\":0.01,\"phi_1\":-0,\"psi_1\":-1.25,\"l_1\":0.5,\"M_phi_1\":6.123233995736766e-17}\n");
  CHECK(writeAll(OutputFormat::JsonLines, kColumns, {}).empty());
  const double inf = std::numeric_limits<double>::infinity();
  CHECK(writeAll(OutputFormat::JsonLines, {"t", "a", "b", "c"},
                 {{1.0, std::numeric_limits<double>::quiet_NaN(), inf, -inf}}) ==
        "{\"t\":1,\"a\":null,\"b\":null,\"c\":null}\n");
}

TEST_CASE("OpenSim .sto: the Storage header with the row count, then tab-separated", "[output]") {
  CHECK(writeAll(OutputFormat::Sto, kColumns, kRows) ==
        "exosim\n"
        "version=1\n"
        "nRows=2\n"
        "nColumns=5\n"
        "inDegrees=no\n"
        "endheader\n"
        "time\tphi_1\tpsi_1\tl_1\tM_phi_1\n"
        "0\t0.1\t-1\t0.51\t1e+05\n"
        "0.01\t-0\t-1.25\t0.5\t6.123233995736766e-17\n");
  // An interrupted run before its first sample: the header still matches the data.
  CHECK(writeAll(OutputFormat::Sto, {"t", "phi_1"}, {}) ==
        "exosim\nversion=1\nnRows=0\nnColumns=2\ninDegrees=no\nendheader\ntime\tphi_1\n");
}

TEST_CASE("the .sto writer streams its rows and gives the header at end()", "[output]") {
  // Rows as they come (the caller keeps them in a Spool, not in memory), the header with
  // their number at the end (issue #11: a .sto run kept every row in memory).
  const auto w = exosim::makeTrajectoryWriter(OutputFormat::Sto, {"t", "x"});
  CHECK(w->headerAtEnd());
  CHECK_FALSE(exosim::makeTrajectoryWriter(OutputFormat::Csv, {"t", "x"})->headerAtEnd());
  std::string text;
  w->begin(text);
  CHECK(text.empty());
  const double r[2] = {0.5, 2.0};
  w->row(r, text);
  CHECK(text == "0.5\t2\n");
  text = "prefix|";  // end() appends
  w->end(text);
  CHECK(text == "prefix|exosim\nversion=1\nnRows=1\nnColumns=2\ninDegrees=no\nendheader\ntime\tx\n");
}

TEST_CASE("output size estimates and --max-output sizes", "[output]") {
  CHECK(exosim::estimatedRows(2.0, 0.01) == 201);
  CHECK(exosim::estimatedRows(1.0, 0.3) == 5);  // 0, 0.3, 0.6, 0.9 and t_end
  CHECK(exosim::estimatedBytes(OutputFormat::Csv, std::size_t{10}, 5.0, 100) == 100 * 10 * exosim::kBytesPerNumber);
  CHECK(exosim::estimatedBytes(OutputFormat::JsonLines, std::size_t{10}, 5.0, 1) > exosim::estimatedBytes(OutputFormat::Csv, std::size_t{10}, 5.0, 1));
  CHECK(*exosim::parseSize("100") == 100);
  CHECK(*exosim::parseSize("2K") == 2048);
  CHECK(*exosim::parseSize("1.5GiB") == 1.5 * 1024 * 1024 * 1024);
  CHECK(*exosim::parseSize("3mb") == 3 * 1024.0 * 1024);
  CHECK(std::isinf(*exosim::parseSize("none")));
  for (const char* bad : {"", "x", "-1", "1Q", "nan"}) CHECK_FALSE(exosim::parseSize(bad));
  CHECK(exosim::formatSize(512) == "512 bytes");
  CHECK(exosim::formatSize(2.0 * 1024 * 1024 * 1024) == "2 GiB");
}

TEST_CASE("column names every format can carry", "[output]") {
  for (OutputFormat f : {OutputFormat::Csv, OutputFormat::JsonLines, OutputFormat::Sto}) {
    CHECK_THROWS_AS(exosim::makeTrajectoryWriter(f, {}), std::invalid_argument);
    CHECK_THROWS_AS(exosim::makeTrajectoryWriter(f, {"time", "x"}), std::invalid_argument);
    for (const char* bad : {"a b", "a,b", "a\tb", "a\"b", "a\\b", ""})
      CHECK_THROWS_AS(exosim::makeTrajectoryWriter(f, {"t", bad}), std::invalid_argument);
  }
}
