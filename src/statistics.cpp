#include "shaker/statistics.hpp"

#include <algorithm>
#include <cmath>

namespace shaker {

Estimate naive_mean(std::span<const double> values) {
  Estimate e;
  e.count = values.size();
  if (values.empty()) return e;
  double sum = 0;
  for (double v : values) sum += v;
  e.mean = sum / values.size();
  if (values.size() < 2) return e;
  double ss = 0;
  for (double v : values) ss += (v - e.mean) * (v - e.mean);
  e.error = std::sqrt(ss / (values.size() - 1) / values.size());
  return e;
}

Estimate blocked_mean(std::span<const double> values) {
  Estimate result = naive_mean(values);
  if (values.size() < 16) return result;
  std::vector<double> block(values.begin(), values.end());
  struct Level {
    double error, error_of_error;
  };
  std::vector<Level> levels;
  while (block.size() >= 8) {
    const Estimate e = naive_mean(block);
    levels.push_back({e.error, e.error / std::sqrt(2.0 * (block.size() - 1))});
    std::vector<double> next(block.size() / 2);
    for (std::size_t k = 0; k < next.size(); ++k) next[k] = 0.5 * (block[2 * k] + block[2 * k + 1]);
    block.swap(next);
  }
  // Plateau: the first level whose error is not exceeded by the next ones beyond their noise.
  for (std::size_t k = 0; k + 1 < levels.size(); ++k) {
    bool plateau = true;
    for (std::size_t m = k + 1; m < levels.size(); ++m)
      if (levels[m].error - levels[k].error > levels[m].error_of_error) plateau = false;
    if (plateau) {
      result.error = levels[k].error;
      result.block_level = static_cast<int>(k);
      return result;
    }
  }
  auto worst = std::max_element(levels.begin(), levels.end(),
                                [](const Level& a, const Level& b) { return a.error < b.error; });
  result.error = worst->error;
  result.block_level = static_cast<int>(worst - levels.begin());
  return result;
}

bool halves_agree(std::span<const double> values, double sigmas) {
  if (values.size() < 4) return true;
  const std::size_t half = values.size() / 2;
  const Estimate a = blocked_mean(values.subspan(0, half));
  const Estimate b = blocked_mean(values.subspan(values.size() - half));
  const double combined = std::hypot(a.error, b.error);
  return std::abs(a.mean - b.mean) <= sigmas * combined;
}

std::size_t settle_index(std::span<const double> values, std::size_t window, double steady, double tolerance) {
  if (values.size() < window || window == 0) return values.size();
  // Running means, scanned from the end: the answer is one past the last window that strays.
  double sum = 0;
  for (std::size_t k = values.size() - window; k < values.size(); ++k) sum += values[k];
  std::size_t answer = values.size() - window + 1;
  for (std::size_t c = values.size() - window + 1; c-- > 0;) {
    if (c + window < values.size()) sum += values[c] - values[c + window];
    if (std::abs(sum / window - steady) > tolerance) return c + 1;
    answer = c;
  }
  return answer;
}

std::size_t mser_truncation(std::span<const double> values, std::size_t batch) {
  const std::size_t n = values.size();
  if (n < 4 * batch) return 0;
  // Suffix sums give each candidate's statistic in O(1).
  std::vector<double> sum(n + 1, 0.0), sum2(n + 1, 0.0);
  for (std::size_t k = n; k-- > 0;) {
    sum[k] = sum[k + 1] + values[k];
    sum2[k] = sum2[k + 1] + values[k] * values[k];
  }
  std::size_t best = 0;
  double best_stat = INFINITY;
  for (std::size_t d = 0; d <= n / 2; d += batch) {
    const double m = static_cast<double>(n - d);
    const double ss = sum2[d] - sum[d] * sum[d] / m;
    const double stat = ss / (m * m);
    if (stat < best_stat) {
      best_stat = stat;
      best = d;
    }
  }
  return best;
}

}  // namespace shaker
