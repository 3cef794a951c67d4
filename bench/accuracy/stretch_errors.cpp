// Do one long run's own errors hold over its stretches? A run's cycles.csv is cut into
// consecutive stretches of n averaged cycles, each stretch's mean gets its error as a run of n
// cycles would quote it (blocked_mean), and the scatter of the stretch means is set against
// the mean quoted error. A ratio near 1: the errors of n-cycle runs are honest in this run; well
// above 1: a mode slower than n cycles, which the n-cycle errors cannot see.
//
//   stretch_errors CYCLES_CSV COLUMN N [SKIP]
//   stretch_errors CYCLES_CSV COLUMN --until-resolved [SKIP]
//
// SKIP (default: the run's equilibration, from summary.json beside the CSV, else 0) drops the
// first cycles. Prints one line: stretches, scatter, mean quoted error, ratio, the share of
// stretches whose error is resolved, and the ratio among those alone.
//
// --until-resolved replays Table 1's stopping rule from starts 300 cycles apart: from 60
// cycles on, looked at every 20, stop when the errors of COLUMN and of Gamma are both resolved
// (at most 5000 cycles); it prints the rms of (mean - whole run's mean) / quoted error over the
// starts, and the same at the median stopping length for comparison (1 for honest errors).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <fstream>
#include <span>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "io/csv_table.hpp"
#include "shaker/statistics.hpp"

namespace {

// The rms z-score of means over the stretches [s, s + length(s)) against the whole series' mean.
template <class Length>
double rms_z(std::span<const double> values, std::size_t starts, std::size_t step, Length length) {
  const double whole = shaker::blocked_mean(values).mean;
  double sum = 0;
  for (std::size_t k = 0; k < starts; ++k) {
    const shaker::Estimate e = shaker::blocked_mean(values.subspan(k * step, length(k)));
    sum += (e.mean - whole) * (e.mean - whole) / (e.error * e.error);
  }
  return std::sqrt(sum / starts);
}

int until_resolved(std::span<const double> values, std::span<const double> gamma) {
  constexpr std::size_t kStep = 300, kFirst = 60, kLook = 20, kLongest = 5000;
  if (values.size() < kLongest + kStep) throw std::runtime_error("fewer than 5300 cycles to replay");
  const std::size_t starts = (values.size() - kLongest) / kStep + 1;
  std::vector<std::size_t> stop(starts);
  for (std::size_t k = 0; k < starts; ++k) {
    std::size_t n = kFirst;
    while (n < kLongest && !(shaker::blocked_mean_resolved(values.subspan(k * kStep, n)) &&
                             shaker::blocked_mean_resolved(gamma.subspan(k * kStep, n))))
      n += kLook;
    stop[k] = n;
  }
  std::vector<std::size_t> sorted = stop;
  std::sort(sorted.begin(), sorted.end());
  const std::size_t median = sorted[sorted.size() / 2];
  const double stopped = rms_z(values, starts, kStep, [&](std::size_t k) { return stop[k]; });
  const double fixed = rms_z(values, starts, kStep, [&](std::size_t) { return median; });
  std::printf("%zu starts: stopping at the first resolved look (median %zu cycles): rms z %.2f; at a fixed %zu cycles: %.2f\n",
              starts, median, stopped, median, fixed);
  return 0;
}

}  // namespace

int main(int argc, char** argv) try {
  if (argc < 4) {
    std::fprintf(stderr, "usage: stretch_errors CYCLES_CSV COLUMN N [SKIP]\n");
    return 2;
  }
  const std::filesystem::path csv = argv[1];
  const std::size_t n = std::strtoul(argv[3], nullptr, 10);
  std::size_t skip = 0;  // (n is 0 with --until-resolved)
  if (argc > 4) {
    skip = std::strtoul(argv[4], nullptr, 10);
  } else if (std::ifstream summary(csv.parent_path() / "summary.json"); summary) {
    skip = nlohmann::json::parse(summary).at("cycles").at("equilibration").get<std::size_t>();
  }
  const auto table = shaker::read_csv(csv);
  const auto& all = table.column(argv[2]);
  if (std::string(argv[3]) == "--until-resolved") return until_resolved(std::span<const double>(all).subspan(skip),
                                                                        std::span<const double>(table.column("Gamma")).subspan(skip));
  if (n < 16 || all.size() < skip + 2 * n) throw std::runtime_error("fewer than two stretches of at least 16 cycles");
  const std::span<const double> values = std::span<const double>(all).subspan(skip);
  std::vector<double> means, errors, resolved_means, resolved_errors;
  for (std::size_t s = 0; s + n <= values.size(); s += n) {
    const shaker::Estimate e = shaker::blocked_mean(values.subspan(s, n));
    means.push_back(e.mean);
    errors.push_back(e.error);
    if (e.resolved) {
      resolved_means.push_back(e.mean);
      resolved_errors.push_back(e.error);
    }
  }
  const auto r = shaker::replica_estimate(means, errors);
  const auto rr = shaker::replica_estimate(resolved_means, resolved_errors);
  std::printf("%s %s: %zu stretches of %zu cycles (after %zu): scatter %.4g, mean quoted error %.4g, ratio %.2f (%.2f-%.2f); "
              "resolved %zu, their ratio %.2f\n",
              csv.c_str(), argv[2], means.size(), n, skip, r.scatter, r.quoted, r.ratio, r.ratio_low, r.ratio_high,
              resolved_means.size(), rr.ratio);
  return 0;
} catch (const std::exception& e) {
  std::fprintf(stderr, "stretch_errors: %s\n", e.what());
  return 1;
}
