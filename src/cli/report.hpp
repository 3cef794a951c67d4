#pragma once
// Human-readable results: the table a run prints, and the rows of a sweep's combined table.
#include <string>
#include <utility>
#include <vector>

#include "shaker/run.hpp"

namespace shaker {

// "12.345 ± 0.012": the error to two significant figures, the mean to the same decimal.
std::string format_estimate(const Estimate& e);
std::string run_report(const RunResult& r);
// A CSV field as RFC 4180 has it: quoted (its quotes doubled) when it holds a comma, a quote or
// a line break.
std::string csv_field(const std::string& text);

struct SweepRow {
  std::string label;
  RunResult result;
  std::vector<std::pair<std::string, std::string>> varied;  // the swept keys, value as written
};
std::string sweep_csv(const std::vector<SweepRow>& rows);
std::string sweep_markdown(const std::vector<SweepRow>& rows, const std::string& title);

}  // namespace shaker
