#include "shaker/statistics.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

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
  e.autocorrelation_error = e.blocking_error = e.error;
  return e;
}

std::string_view Estimate::unresolved_reason() const {
  if (resolved) return "";
  if (curve.empty()) return "too few values to block";
  if (!plateau) return "the blocking curve has no plateau with 32 blocks";
  if (!window_found) return "the autocorrelations last longer than an eighth of the series";
  if (!window_short) return "the series is too short against its autocorrelation time";
  return "blocking and the autocorrelation time disagree";
}

namespace {

// The blocking curve may rise past a level by this many of the coarser level's uncertainty
// before that level no longer counts as on the plateau; the two errors may differ by this
// many of their combined uncertainty and still agree.
constexpr double kRiseSigmas = 2.0, kAgreeSigmas = 2.0;
// autocorrelation_error counts as known when its relative uncertainty is at most this.
constexpr double kWindowRelativeError = 0.2;
// A spread below this fraction of the largest |value| is round-off.
constexpr double kRoundOff = 1e-12;

// The 99% quantile of chi^2 with k degrees of freedom (Wilson-Hilferty; within 1% for k >= 1).
double chi2_quantile_99(int k) {
  const double z = 2.3263478740408408;  // the standard normal's 99% quantile
  const double a = 2.0 / (9.0 * k);
  const double c = 1.0 - a + z * std::sqrt(a);
  return k * c * c * c;
}

// The regularized lower incomplete gamma function P(a, x): its series below x = a + 1, else 1
// less the continued fraction of Q (modified Lentz), both to round-off.
double gamma_p(double a, double x) {
  if (x <= 0) return 0;
  const double log_front = a * std::log(x) - x - std::lgamma(a);
  if (x < a + 1) {
    double term = 1 / a, sum = term;
    for (int k = 1; k < 1000 && std::abs(term) > 1e-17 * std::abs(sum); ++k) sum += term *= x / (a + k);
    return sum * std::exp(log_front);
  }
  const double tiny = 1e-300;
  double b = x + 1 - a, c = 1 / tiny, d = 1 / b, f = d;
  for (int i = 1; i < 1000; ++i) {
    const double an = -i * (i - a);
    b += 2;
    d = an * d + b;
    d = 1 / (std::abs(d) < tiny ? tiny : d);
    c = b + an / c;
    if (std::abs(c) < tiny) c = tiny;
    f *= d * c;
    if (std::abs(d * c - 1) < 1e-16) break;
  }
  return 1 - std::exp(log_front) * f;
}

// The regularized incomplete beta function I_x(a, b) from its continued fraction, evaluated
// by the modified Lentz method on the side of x where it converges fast.
double incomplete_beta(double a, double b, double x) {
  if (x <= 0) return 0;
  if (x >= 1) return 1;
  if (x > (a + 1) / (a + b + 2)) return 1 - incomplete_beta(b, a, 1 - x);
  const double tiny = 1e-300;
  double f = 1, c = 1, d = 0;
  for (int i = 0; i <= 500; ++i) {
    const int m = i / 2;
    const double term = i == 0       ? 1.0
                        : i % 2 == 0 ? m * (b - m) * x / ((a + 2 * m - 1) * (a + 2 * m))
                                     : -(a + m) * (a + b + m) * x / ((a + 2 * m) * (a + 2 * m + 1));
    d = 1 + term * d;
    d = 1 / (std::abs(d) < tiny ? tiny : d);
    c = 1 + term / c;
    if (std::abs(c) < tiny) c = tiny;
    f *= c * d;
    if (std::abs(1 - c * d) < 1e-15) break;
  }
  const double log_front = std::lgamma(a + b) - std::lgamma(a) - std::lgamma(b) + a * std::log(x) + b * std::log1p(-x);
  return std::exp(log_front) / a * (f - 1);
}

// P(|T| >= t) for Student's T with nu degrees of freedom.
double student_two_sided(double t, double nu) { return incomplete_beta(nu / 2, 0.5, nu / (nu + t * t)); }

// The twiddle factors of a size-n transform, level by level: level len (2, 4, ..., n) holds
// cos and -/+sin of 2 pi k / n at k = 0, stride, 2 stride, ... (stride = n / len), contiguous so
// that each butterfly loop streams them. Kept per thread for the last size: the schedule
// transforms series of about the same length every few cycles.
struct Twiddles {
  std::size_t n = 0;
  std::vector<double> cosine, sine;  // level len starts at len / 2 - 1
};

const Twiddles& twiddles(std::size_t n, bool inverse) {
  thread_local Twiddles t[2];
  Twiddles& w = t[inverse];
  if (w.n == n) return w;
  std::vector<double> cosine(n / 2), sine(n / 2);
  for (std::size_t k = 0; k < n / 2; ++k) {
    cosine[k] = std::cos(2 * std::numbers::pi * k / n);
    sine[k] = (inverse ? 1 : -1) * std::sin(2 * std::numbers::pi * k / n);
  }
  w.n = n;
  w.cosine.assign(n > 1 ? n - 1 : 0, 0.0);
  w.sine.assign(w.cosine.size(), 0.0);
  for (std::size_t len = 2; len <= n; len <<= 1) {
    const std::size_t half = len / 2, stride = n / len;
    for (std::size_t k = 0; k < half; ++k) {
      w.cosine[half - 1 + k] = cosine[k * stride];
      w.sine[half - 1 + k] = sine[k * stride];
    }
  }
  return w;
}

// In-place radix-2 FFT of re + i im (size a power of 2). Compiled twice, AVX2 where the CPU has
// it: the butterflies are independent, so vectors give the same values (no FMA: -ffp-contract=off).
__attribute__((target_clones("default", "arch=x86-64-v3"))) void fft(std::vector<double>& re_v, std::vector<double>& im_v, bool inverse) {
  const std::size_t n = re_v.size();
  double* __restrict re = re_v.data();
  double* __restrict im = im_v.data();
  for (std::size_t i = 1, j = 0; i < n; ++i) {  // bit-reversed order
    std::size_t bit = n >> 1;
    for (; j & bit; bit >>= 1) j ^= bit;
    j ^= bit;
    if (i < j) {
      std::swap(re[i], re[j]);
      std::swap(im[i], im[j]);
    }
  }
  const Twiddles& w = twiddles(n, inverse);
  for (std::size_t len = 2; len <= n; len <<= 1) {
    const std::size_t half = len / 2;
    const double* __restrict cosine = w.cosine.data() + (half - 1);
    const double* __restrict sine = w.sine.data() + (half - 1);
    for (std::size_t i = 0; i < n; i += len) {
      double* __restrict ra = re + i;
      double* __restrict ia = im + i;
      double* __restrict rb = re + i + half;
      double* __restrict ib = im + i + half;
      for (std::size_t k = 0; k < half; ++k) {
        const double c = cosine[k], s = sine[k];
        const double vr = rb[k] * c - ib[k] * s, vi = rb[k] * s + ib[k] * c;
        rb[k] = ra[k] - vr;
        ib[k] = ia[k] - vi;
        ra[k] += vr;
        ia[k] += vi;
      }
    }
  }
}

// The autocovariances gamma(t) = sum_k d_k d_{k+t} / (n - t) of d for every lag, in O(n log n).
std::vector<double> autocovariances(std::span<const double> d) {
  const std::size_t n = d.size();
  std::size_t size = 1;
  while (size < 2 * n) size <<= 1;  // zero padding: no wrap-around
  std::vector<double> re(size, 0.0), im(size, 0.0);
  std::copy(d.begin(), d.end(), re.begin());
  fft(re, im, false);
  for (std::size_t k = 0; k < size; ++k) {
    re[k] = re[k] * re[k] + im[k] * im[k];
    im[k] = 0;
  }
  fft(re, im, true);
  std::vector<double> gamma(n);
  for (std::size_t t = 0; t < n; ++t) gamma[t] = re[t] / size / (n - t);
  return gamma;
}

constexpr std::size_t kLagLanes = 8;

// gamma(t0) ... gamma(t0 + kLagLanes - 1) of d directly, in one pass: each lag's sum still adds its terms in
// the order of k (the value of a sum of its own), and the lanes are independent (so AVX2, as
// in fft(), changes nothing).
__attribute__((target_clones("default", "arch=x86-64-v3"))) void lag_sums(std::span<const double> values, std::size_t t0,
                                                                          double* gamma) {
  constexpr std::size_t lanes = kLagLanes;
  const std::size_t n = values.size();
  const double* __restrict d = values.data();
  double sum[lanes] = {};
  const std::size_t common = n > t0 + lanes - 1 ? n - (t0 + lanes - 1) : 0;  // k where every lane has a term
  for (std::size_t k = 0; k < common; ++k)
    for (std::size_t j = 0; j < lanes; ++j) sum[j] += d[k] * d[k + t0 + j];
  for (std::size_t j = 0; j < lanes; ++j) {
    const std::size_t t = t0 + j;
    for (std::size_t k = common; k + t < n; ++k) sum[j] += d[k] * d[k + t];
    gamma[j] = t < n ? sum[j] / (n - t) : 0.0;
  }
}

// gamma(t) on demand: lag by lag while few are asked for (the sums below usually stop within
// a few tens of lags, O(n) each), every lag at once by FFT beyond a few hundred.
class Autocovariance {
 public:
  explicit Autocovariance(std::span<const double> d) : d_(d) {}
  double operator()(std::size_t t) {
    if (t < kDirectLags) {
      while (t >= direct_.size()) direct_lags(direct_.size());
      return direct_[t];
    }
    if (all_.empty()) all_ = autocovariances(d_);
    return all_[t];
  }

 private:
  static constexpr std::size_t kDirectLags = 256;  // a multiple of kLagLanes
  void direct_lags(std::size_t t0) {
    direct_.resize(t0 + kLagLanes);
    lag_sums(d_, t0, direct_.data() + t0);
  }
  std::span<const double> d_;
  std::vector<double> direct_;  // lags below kDirectLags, computed kLagLanes at a time
  std::vector<double> all_;
};

// The integrated autocorrelation time of residuals d (the values less `fitted` fitted
// parameters: their mean, or a line), by Geyer's initial monotone sequence: the sums of
// neighbouring autocovariances gamma(2m) + gamma(2m+1) are positive for a reversible process,
// so they are summed while they stay positive, each capped by the one before. That follows a
// slow tail of small correlation further than a fixed multiple of tau would.
void autocorrelation_sum(std::span<const double> d, int fitted, Estimate& e) {
  const std::size_t n = d.size();
  Autocovariance gamma(d);
  const double variance_0 = gamma(0);
  if (!(variance_0 > 0)) {  // no residuals: the fit is exact
    e.autocorrelation_error = 0;
    e.window_found = e.window_short = true;
    return;
  }
  double sum = -variance_0, previous = INFINITY;
  std::size_t pairs = 0;
  for (; 2 * pairs + 1 <= n / 8; ++pairs) {
    const double pair = std::min(previous, gamma(2 * pairs) + gamma(2 * pairs + 1));
    if (pair <= 0) {
      e.window_found = true;
      break;
    }
    sum += 2 * pair;
    previous = pair;
  }
  const std::size_t window = pairs == 0 ? 0 : 2 * pairs - 1;
  if (pairs == 0) sum = 0;  // anticorrelated at lag 1: the mean is better known than the naive error says
  // Each residual autocovariance falls short by about the variance of the fitted mean (and
  // slope): E[sum] = 2 tau sigma^2 (1 - fitted (2 window + 1) / n).
  const double long_run = std::max(0.0, sum / (1 - fitted * (2.0 * window + 1) / n));  // 2 tau sigma^2
  const double variance = variance_0 + fitted * long_run / n;
  e.window = window;
  e.tau = long_run / (2 * variance);
  e.tau_error = e.tau * std::sqrt(2 * (2.0 * window + 1) / n);
  e.autocorrelation_error = std::sqrt(long_run / n);
  e.window_short = e.window_found && std::sqrt((2.0 * window + 1) / (2.0 * n)) <= kWindowRelativeError;
}

// Blocking (Flyvbjerg and Petersen 1989) of residuals d down to 8 blocks. The M-test (Jonsson,
// Phys. Rev. E 98, 043304, 2018) finds the first level j0 whose blocks are uncorrelated: there
// n (gamma / s^2)^2, with gamma the lag-1 autocovariance and s^2 the variance of its n blocks,
// is chi^2 with one degree of freedom, so summed over j0 and every coarser level it is chi^2
// with as many degrees as levels, and stays below its 99% quantile. Blocks of b values
// underestimate the error by about tau / (2b), and the M-test cannot see a lag-1 correlation
// below its noise, so the curve may still rise after j0: the error is the largest from j0 over
// the levels that measure it to 13% (kResolvedBlocks blocks). The plateau is the first level
// from j0 that no coarser one rises past by more than kRiseSigmas of its uncertainty
// error / sqrt(2 (blocks - 1)); a curve still rising at kResolvedBlocks is not resolved.
void blocking(std::span<const double> d, int fitted, Estimate& e) {
  std::vector<double> block(d.begin(), d.end());
  std::vector<double> statistic;  // each level's n (gamma / s^2)^2
  for (std::size_t size = 1; block.size() >= 8; size *= 2) {
    const std::size_t n = block.size();
    double mean = 0;
    for (double v : block) mean += v;
    mean /= n;
    double ss = 0, lag1 = 0;
    for (std::size_t k = 0; k < n; ++k) ss += (block[k] - mean) * (block[k] - mean);
    for (std::size_t k = 0; k + 1 < n; ++k) lag1 += (block[k] - mean) * (block[k + 1] - mean);
    const double variance = ss / n, gamma = lag1 / n;
    statistic.push_back(variance > 0 ? n * (gamma / variance) * (gamma / variance) : 0.0);
    e.curve.push_back({size, n, std::sqrt(ss / (n * (n - static_cast<double>(fitted))))});
    std::vector<double> next(n / 2);
    for (std::size_t k = 0; k < next.size(); ++k) next[k] = 0.5 * (block[2 * k] + block[2 * k + 1]);
    block.swap(next);
  }
  const int count = static_cast<int>(e.curve.size());
  const auto uncertainty = [&](int j) { return e.curve[j].error / std::sqrt(2.0 * (e.curve[j].blocks - 1)); };
  std::vector<double> tail(count + 1, 0.0);  // tail[j]: the statistics of levels j and coarser, summed
  for (int j = count - 1; j >= 0; --j) tail[j] = tail[j + 1] + statistic[j];
  int first = 0;
  while (first < count && !(tail[first] < chi2_quantile_99(count - first))) ++first;
  const bool uncorrelated = first < count;
  // Correlated at every level: the series is too short; the largest error is the least wrong.
  int last = count - 1;
  if (uncorrelated) {
    int plateau = first;
    const auto risen_past = [&](int j) {
      for (int k = j + 1; k < count; ++k)
        if (e.curve[k].error > e.curve[j].error + kRiseSigmas * uncertainty(k)) return true;
      return false;
    };
    while (plateau < count - 1 && risen_past(plateau)) ++plateau;
    e.plateau = e.curve[plateau].blocks >= kResolvedBlocks;
    last = plateau;
    while (last + 1 < count && e.curve[last + 1].blocks >= kResolvedBlocks) ++last;
  } else {
    first = 0;
  }
  int chosen = first;
  for (int j = first; j <= last; ++j)
    if (e.curve[j].error > e.curve[chosen].error) chosen = j;
  e.block_level = chosen;
  e.blocks = e.curve[chosen].blocks;
  e.blocking_error = e.curve[chosen].error;
}

// True when the spread of the values is round-off: their mean is known exactly.
bool round_off(std::span<const double> values, const Estimate& naive) {
  double largest = 0;
  for (double v : values) largest = std::max(largest, std::abs(v));
  return naive.error * std::sqrt(static_cast<double>(values.size())) <= kRoundOff * largest;
}

// The estimate of the mean of `values` from their residuals `d` after `fitted` parameters.
// With `resolved_only`, only `resolved` is sure to be right: the autocorrelation sum is skipped
// when blocking has already refused.
Estimate estimate(std::span<const double> values, std::span<const double> d, int fitted, bool resolved_only = false) {
  Estimate e = naive_mean(values);
  e.blocks = values.size();
  if (values.size() >= 16) blocking(fitted == 1 ? values : d, fitted, e);  // it removes each level's mean itself
  if (values.size() >= 2 && round_off(values, e)) {
    e.error = e.blocking_error = e.autocorrelation_error = 0;
    e.tau = 0.5;
    e.plateau = e.window_found = e.window_short = e.resolved = true;
    return e;
  }
  if (values.size() < 16 || (resolved_only && !e.plateau)) return e;
  autocorrelation_sum(d, fitted, e);
  // Each error's relative uncertainty: blocking's at its level, the sum's (Madras and Sokal) as
  // half tau's; both measure the same data, so their difference scatters less than this.
  const double blocking_spread = e.blocking_error / std::sqrt(2.0 * (e.blocks - 1));
  const double sum_spread = e.autocorrelation_error * std::sqrt((2.0 * e.window + 1) / (2.0 * e.count));
  e.errors_agree = std::abs(e.blocking_error - e.autocorrelation_error) <=
                   kAgreeSigmas * std::hypot(blocking_spread, sum_spread);
  e.error = std::max(e.blocking_error, e.autocorrelation_error);
  e.resolved = e.plateau && e.window_short && e.errors_agree;
  return e;
}

double mean_of(std::span<const double> values) {
  double sum = 0;
  for (double v : values) sum += v;
  return values.empty() ? 0.0 : sum / values.size();
}

}  // namespace

double chi2_quantile(double p, int k) {
  // Bisection on the distribution function P(k/2, x/2), bracketed by doubling.
  double lo = 0, hi = k + 1.0;
  while (gamma_p(k / 2.0, hi / 2) < p) hi *= 2;
  for (int i = 0; i < 200 && hi - lo > 1e-14 * hi; ++i) {
    const double mid = 0.5 * (lo + hi);
    (gamma_p(k / 2.0, mid / 2) < p ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

ReplicaEstimate replica_estimate(std::span<const double> means, std::span<const double> errors) {
  ReplicaEstimate r;
  r.replicas = means.size();
  if (means.size() < 2) return r;
  const double n = static_cast<double>(means.size());
  r.mean = mean_of(means);
  double ss = 0;
  for (double m : means) ss += (m - r.mean) * (m - r.mean);
  r.scatter = std::sqrt(ss / (n - 1));
  r.error = r.scatter / std::sqrt(n);
  r.quoted = mean_of(errors);
  if (r.quoted > 0) {
    const int dof = static_cast<int>(means.size()) - 1;
    r.ratio = r.scatter / r.quoted;
    r.ratio_low = r.ratio * std::sqrt(dof / chi2_quantile(0.975, dof));
    r.ratio_high = r.ratio * std::sqrt(dof / chi2_quantile(0.025, dof));
  }
  return r;
}

Estimate blocked_mean(std::span<const double> values) {
  const double mean = mean_of(values);
  std::vector<double> d(values.begin(), values.end());
  for (double& v : d) v -= mean;
  return estimate(values, d, 1);
}

bool blocked_mean_resolved(std::span<const double> values) {
  const double mean = mean_of(values);
  std::vector<double> d(values.begin(), values.end());
  for (double& v : d) v -= mean;
  return estimate(values, d, 1, true).resolved;
}

DriftTest drift_test(std::span<const double> values, double refusal_rate) {
  DriftTest test;
  const std::size_t n = values.size(), half = n / 2;
  if (n < 4) return test;
  test.first = mean_of(values.subspan(0, half));
  test.second = mean_of(values.subspan(n - half));
  if (round_off(values, naive_mean(values))) return test;
  // The residuals of the least-squares line through the series.
  const double mean = mean_of(values), centre = (n - 1) / 2.0;
  double sxy = 0, sxx = 0;
  for (std::size_t k = 0; k < n; ++k) {
    sxy += (k - centre) * (values[k] - mean);
    sxx += (k - centre) * (k - centre);
  }
  const double slope = sxy / sxx;
  std::vector<double> d(n);
  for (std::size_t k = 0; k < n; ++k) d[k] = values[k] - mean - slope * (k - centre);
  const Estimate e = estimate(values, d, 2);
  if (e.error == 0) {  // an exact line with a slope
    test.steady = false;
    test.p = 0;
    return test;
  }
  test.error = 2 * e.error;
  // Student's t holds when both estimates saw the correlations end; otherwise the error may be
  // short by a factor the data cannot tell, and only a gross difference counts.
  test.dof = e.window_found && e.plateau ? n / (2.0 * e.window + 1) : 2.0;
  test.p = student_two_sided(std::abs(test.second - test.first) / test.error, test.dof);
  test.steady = test.p >= refusal_rate;
  return test;
}

bool halves_agree(std::span<const double> values) { return drift_test(values).steady; }

bool halves_agree(std::span<const double> values, double sigmas) {
  const DriftTest test = drift_test(values);
  return test.error == 0 ? test.steady : std::abs(test.second - test.first) <= sigmas * test.error;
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

std::size_t settle_window(std::size_t n, double mean_error, std::size_t window, double tolerance) {
  std::size_t w = std::max<std::size_t>(window, 1);
  while (mean_error * std::sqrt(static_cast<double>(n) / static_cast<double>(w)) > tolerance / 4) {
    w *= 2;
    if (4 * w > n) return 0;
  }
  return w;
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
