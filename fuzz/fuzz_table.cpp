// libFuzzer target: the CSV reader of `table` signals (src/cli/table_csv.hpp), then
// exodyn::Table on what it accepts (tools/ci/fuzz.sh runs it).
//
// The first byte picks the table's kind (bit 0: periodic, bit 1: cubic); the rest is the
// file's text. Beyond the sanitizers' findings, a broken promise aborts:
//   * at most kMaxCsvErrors + 1 errors; makeTable gives a table exactly when there is none;
//   * rows accepted by parseTableCsv are finite, at least 2, with strictly increasing times;
//   * a linear table's value lies between its smallest and largest sample.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>
#include <vector>

#include "fuzz_common.hpp"
#include "table_csv.hpp"

const char* const exofuzz::kFuzzerName = "fuzz_table";

namespace {
using exofuzz::broken;
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const bool periodic = (data[0] & 1) != 0;
  const auto interpolation =
      (data[0] & 2) != 0 ? exodyn::Table::Interpolation::Cubic : exodyn::Table::Interpolation::Linear;
  const std::string text(reinterpret_cast<const char*>(data + 1), size - 1);

  exosim::CsvRows rows;
  const std::vector<exosim::CsvError> parse_errors = exosim::parseTableCsv(text, periodic, &rows);
  if (parse_errors.size() > exosim::kMaxCsvErrors + 1) broken("more errors than kMaxCsvErrors + 1");
  for (const exosim::CsvError& e : parse_errors)
    if (e.message.empty()) broken("an empty error message");
  if (parse_errors.empty()) {
    const std::size_t n = rows.t.size();
    if (n < 2 || rows.v.size() != n) broken("accepted rows: fewer than 2, or sizes differ");
    for (std::size_t k = 0; k < n; ++k) {
      if (!std::isfinite(rows.t[k]) || !std::isfinite(rows.v[k])) broken("accepted a non-finite number");
      if (k > 0 && !(rows.t[k] > rows.t[k - 1])) broken("accepted times that do not increase");
    }
  }

  std::vector<exosim::CsvError> errors;
  const std::shared_ptr<const exodyn::Table> table =
      exosim::makeTable(text, interpolation, periodic, &errors);
  if ((table == nullptr) == errors.empty()) broken("makeTable: a table and errors, or neither");
  if (!table) return 0;

  const std::vector<double>& t = table->times();
  const std::vector<double>& v = table->values();
  const double lo = *std::min_element(v.begin(), v.end()), hi = *std::max_element(v.begin(), v.end());
  const double slack = 1e-12 * std::max(std::abs(lo), std::abs(hi));
  const double span = t.back() - t.front();
  const double probes[] = {t.front() - 1.0, t.front(), t.front() + 0.37 * span,
                           0.5 * (t[0] + t[1]), t.back(), t.back() + 0.5 * span};
  for (double at : probes) {
    double value = 0, rate = 0, accel = 0;
    table->eval(at, value, rate, accel);
    if (interpolation == exodyn::Table::Interpolation::Linear && std::isfinite(span) &&
        !(value >= lo - slack && value <= hi + slack))
      broken("a linear table's value outside the range of its samples");
  }
  return 0;
}
