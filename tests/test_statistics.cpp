// Blocking errors on series with known correlation.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "engine/rng.hpp"
#include "shaker/statistics.hpp"

using namespace shaker;

namespace {

// A stationary AR(1) series x_k = phi x_{k-1} + noise (unit noise, x_0 drawn from the
// stationary law N(0, 1 / (1 - phi^2))), or with phi < 0 white noise plus 18% of the variance
// in a slow AR(1) of phi 0.9: a fast observable with a small slow mode, whose blocking curve
// keeps rising long after the lag-1 correlation has vanished.
constexpr double kSlowMode = -1;
void fill_ar1(Rng& rng, double phi, std::vector<double>& x) {
  if (phi == kSlowMode) {
    const double slow = 0.9;
    double v = rng.normal();
    for (auto& e : x) {
      e = std::sqrt(0.82) * rng.normal() + std::sqrt(0.18) * v;
      v = slow * v + std::sqrt(1 - slow * slow) * rng.normal();
    }
    return;
  }
  double v = rng.normal() / std::sqrt(1 - phi * phi);
  for (auto& e : x) {
    e = v;
    v = phi * v + rng.normal();
  }
}

// The variance of the mean of n values of AR(1) (unit variance, correlation phi^t), exactly:
// (1/n) [(1 + phi) / (1 - phi) - 2 phi (1 - phi^n) / (n (1 - phi)^2)].
double ar1_mean_variance(double phi, double n) {
  return ((1 + phi) / (1 - phi) - 2 * phi * (1 - std::pow(phi, n)) / (n * (1 - phi) * (1 - phi))) / n;
}

// The true standard error of the mean of n values of fill_ar1's series.
double true_error(double phi, double n) {
  if (phi == kSlowMode) return std::sqrt(0.82 / n + 0.18 * ar1_mean_variance(0.9, n));
  return std::sqrt(ar1_mean_variance(phi, n) / (1 - phi * phi));
}

// Over `series` independent series of n values: the true error against the mean quoted one,
// the fraction outside two quoted errors, the fraction resolved and, among those, the true
// error against the mean quoted one; the drift test's refusals of the steady series and of
// the same series with a linear drift whose halves differ by `drift` true standard errors of
// that difference.
struct Calibration {
  double true_over_quoted = 0, outside_2 = 0, resolved = 0, true_over_resolved = 0;
  double refused = 0, refused_4_sigma = 0, caught = 0;
};
Calibration calibrate(double phi, std::size_t n, int series, double drift, std::uint64_t seed) {
  Rng rng(seed);
  Calibration c;
  const double truth = true_error(phi, n), difference_error = std::sqrt(2.0) * true_error(phi, n / 2);
  double quoted = 0, quoted_resolved = 0;
  std::vector<double> x(n), drifting(n);
  for (int s = 0; s < series; ++s) {
    fill_ar1(rng, phi, x);
    const Estimate e = blocked_mean(x);
    quoted += e.error;
    c.outside_2 += std::abs(e.mean) > 2 * e.error;
    if (e.resolved) {
      c.resolved += 1;
      quoted_resolved += e.error;
    }
    c.refused += !halves_agree(x);
    c.refused_4_sigma += !halves_agree(x, 4.0);
    const double slope = drift * difference_error / (n / 2.0);
    for (std::size_t k = 0; k < n; ++k) drifting[k] = x[k] + slope * k;
    c.caught += !halves_agree(drifting);
  }
  c.true_over_quoted = truth / (quoted / series);
  c.true_over_resolved = c.resolved > 0 ? truth / (quoted_resolved / c.resolved) : 0;
  c.outside_2 /= series;
  c.refused /= series;
  c.refused_4_sigma /= series;
  c.caught /= series;
  c.resolved /= series;
  return c;
}

}  // namespace

// Not run by ctest (hidden tag): prints the calibration tables of the report.
//   build/tests/test_shaker "[.calibration]"
TEST_CASE("calibration tables of the errors and of the drift test on AR(1) series", "[.calibration]") {
  std::printf("phi    n      true/quoted  outside 2q  resolved  true/quoted(resolved)  refused  refused(4 sigma)  "
              "caught(4 SE)  caught(6 SE)\n");
  for (double phi : {0.5, 0.8, 0.9, 0.95, kSlowMode})
    for (std::size_t n : {200, 500, 2000, 10000}) {
      const std::uint64_t seed = 1000 + n + static_cast<std::uint64_t>(100 * (phi + 1));
      const Calibration c = calibrate(phi, n, 2000, 4.0, seed), c6 = calibrate(phi, n, 2000, 6.0, seed);
      std::printf("%-6s %-6zu %-12.3f %-11.3f %-9.3f %-22.3f %-8.4f %-17.4f %-13.3f %.3f\n",
                  phi == kSlowMode ? "slow" : std::to_string(phi).substr(0, 4).c_str(), n, c.true_over_quoted,
                  c.outside_2, c.resolved, c.true_over_resolved, c.refused, c.refused_4_sigma, c.caught, c6.caught);
      std::fflush(stdout);
    }
}

TEST_CASE("blocking recovers the standard error of an AR(1) series", "[statistics]") {
  // x_k = phi x_{k-1} + noise: the variance of the mean of n values is
  // sigma^2/n (1 + phi)/(1 - phi) with sigma^2 = 1/(1 - phi^2) for unit noise.
  const double phi = 0.9;
  const std::size_t n = 1 << 16;
  const double expected = std::sqrt(1.0 / (1 - phi * phi) / n * (1 + phi) / (1 - phi));
  // Average the estimate over independent series so that the test's own noise is small.
  double sum = 0;
  const int series = 20;
  for (int s = 0; s < series; ++s) {
    Rng rng(100 + s);
    std::vector<double> x(n);
    double v = 0;
    for (auto& e : x) e = v = phi * v + rng.normal();
    const Estimate est = blocked_mean(x);
    sum += est.error;
    CHECK(est.resolved);  // correlation time ~19 values against 65536
    // The naive error underestimates by sqrt((1 + phi)/(1 - phi)) ~ 4.4.
    CHECK(naive_mean(x).error < 0.3 * expected);
  }
  // The blocked estimate's relative scatter per series is ~10%: the mean of 20 is good to ~3%.
  CHECK(sum / series == Approx(expected).epsilon(0.1));
}

TEST_CASE("the drift test and the settling time", "[statistics]") {
  Rng rng(3);
  std::vector<double> flat(2000), drift(2000);
  for (std::size_t k = 0; k < flat.size(); ++k) {
    flat[k] = rng.normal();
    drift[k] = rng.normal() + 1e-3 * k;
  }
  CHECK(halves_agree(flat, 4.0));
  CHECK_FALSE(halves_agree(drift, 4.0));
  CHECK(halves_agree(flat));
  CHECK_FALSE(halves_agree(drift));
  // A relaxation exp(-k/50) from 1 to 0: |running mean over 10| < 0.05 from k ~ 50 ln(20) - 5.
  std::vector<double> relax(1000);
  for (std::size_t k = 0; k < relax.size(); ++k) relax[k] = std::exp(-double(k) / 50.0);
  const std::size_t settle = settle_index(relax, 10, 0.0, 0.05);
  CHECK(settle > 140);
  CHECK(settle < 150);
}

TEST_CASE("the equilibration window grows until noise cannot stray past the tolerance", "[statistics]") {
  // Tolerance 0.03: a window's mean may scatter by 0.0075. White noise of SD 0.04 over 8000
  // values has a mean error of 0.04 / sqrt(8000) (blocking measures it to a few per cent) and
  // window means scattering by 0.04 / sqrt(w): 0.0089 at w = 20, 0.0063 at w = 40.
  Rng rng(11);
  std::vector<double> x(8000);
  for (auto& v : x) v = 0.4 + 0.04 * rng.normal();
  CHECK(settle_window(x.size(), blocked_mean(x).error, 20, 0.03) == 40);
  // A transient 0.1 above for the first 300 values: a 40-value mean strays while more than 30%
  // of it lies in the transient, i.e. up to c = 288 (its noise, 0.0063, moves that by ~2).
  for (std::size_t k = 0; k < 300; ++k) x[k] += 0.1;
  const std::size_t settle = settle_index(x, 40, 0.4, 0.03);
  CHECK(settle >= 280);
  CHECK(settle <= 300);
  // Quiet enough at the first window; and noise of SD 1 would need w >= (1 / 0.0075)^2 ~ 17800,
  // more than a quarter of 1000 values.
  CHECK(settle_window(1000, 0.001 / std::sqrt(1000.0), 20, 0.03) == 20);
  CHECK(settle_window(1000, 1.0 / std::sqrt(1000.0), 20, 0.03) == 0);
}

TEST_CASE("the blocking curve: every level, the chosen one giving the error", "[statistics]") {
  // AR(1) with phi = 0.9 over 1000 values: blocks of 1, 2, 4, ... 64 values (1000 of them,
  // then 500, 250, 125, 62, 31, 15), the errors rising from the naive one towards the plateau
  // sqrt((1 + phi) / (1 - phi)) = 4.4 times higher. With blocks of b values the expected ratio
  // is sqrt(19 - 2 phi (1 - phi^b) / (b (1 - phi)^2)): 2.5 at b = 8, from 125 blocks (+-6%).
  Rng rng(5);
  std::vector<double> x(1000);
  double v = 0;
  for (auto& e : x) e = v = 0.9 * v + rng.normal();
  const Estimate est = blocked_mean(x);
  REQUIRE(est.curve.size() == 7);
  std::size_t blocks = x.size();
  for (std::size_t k = 0; k < est.curve.size(); ++k) {
    CHECK(est.curve[k].block == std::size_t{1} << k);
    CHECK(est.curve[k].blocks == blocks);
    blocks /= 2;
  }
  CHECK(est.curve[0].error == naive_mean(x).error);
  // The quoted error is the larger of blocking's and the autocorrelation time's.
  CHECK(est.curve.at(est.block_level).error == est.blocking_error);
  CHECK(est.error == std::max(est.blocking_error, est.autocorrelation_error));
  CHECK(est.curve.at(est.block_level).blocks == est.blocks);
  CHECK(est.curve[3].error > 2 * est.curve[0].error);
  // Too short to block: no curve.
  CHECK(blocked_mean(std::vector<double>(x.begin(), x.begin() + 15)).curve.empty());
}

TEST_CASE("an error is resolved only when blocking finds its plateau with enough blocks", "[statistics]") {
  // White noise of 4096 values: the plateau is the first level (4096 blocks).
  Rng rng(7);
  std::vector<double> white(4096);
  for (auto& e : white) e = rng.normal();
  const Estimate w = blocked_mean(white);
  CHECK(w.resolved);
  CHECK(w.blocks >= kResolvedBlocks);
  // AR(1) with phi = 0.999: correlation time ~2000 values, as long as half the series, so no
  // level with 32 blocks (128 values each) can have reached the plateau.
  std::vector<double> slow(4096);
  double v = 0;
  for (auto& e : slow) e = v = 0.999 * v + rng.normal();
  const Estimate s = blocked_mean(slow);
  CHECK_FALSE(s.resolved);
  // The true error of that mean is sigma sqrt((1 + phi) / ((1 - phi) n)) / sqrt(1 - phi^2) ~ 15.6;
  // whatever blocking reports falls short of it, which is why it is flagged.
  CHECK(s.error < 15.6);
  // Too short for any blocking: the naive error, unresolved.
  const Estimate tiny = blocked_mean(std::vector<double>(white.begin(), white.begin() + 10));
  CHECK_FALSE(tiny.resolved);
  CHECK(tiny.blocks == 10);
}

TEST_CASE("quoted errors of short correlated series are as large as the scatter of their means", "[statistics]") {
  // 2000 series each. The mean of 2000 quoted errors, each uncertain by ~25%, is known to 0.6%;
  // what the estimators may be off by is a few per cent: the larger of two estimates sits above
  // either by ~3-5%, and the autocorrelation sum stops where phi^W ~ 1/sqrt(n), dropping ~2% of
  // the error. Hence 0.9-1.1 for the true error over the mean quoted one (blocking alone at the
  // M-test level: 1.28-1.42 here).
  // An error with relative uncertainty r makes |mean - mu| / error a Student t with about
  // 1 / (2 r^2) degrees of freedom; r ~ sqrt((2W + 1) / 2n) with W ~ ln(sqrt n) / -ln(phi):
  // phi 0.8, n 500: W ~ 14, 17 degrees, P(|t| > 2) = 6.2%; phi 0.9, n 500 and phi 0.8, n 200:
  // W ~ 30 and 12, 8 degrees, 8.0%. Plus three binomial SDs (0.6%): at most 8% and 10%.
  struct Case {
    double phi;
    std::size_t n;
    double outside_2_at_most;
  };
  for (const Case c : {Case{0.8, 500, 0.08}, Case{0.9, 500, 0.10}, Case{0.8, 200, 0.10}}) {
    Rng rng(20 + c.n + static_cast<std::uint64_t>(10 * c.phi));
    const int series = 2000;
    std::vector<double> x(c.n);
    double quoted = 0;
    int outside = 0;
    for (int s = 0; s < series; ++s) {
      fill_ar1(rng, c.phi, x);
      const Estimate e = blocked_mean(x);
      quoted += e.error;
      outside += std::abs(e.mean) > 2 * e.error;
    }
    const double ratio = true_error(c.phi, c.n) / (quoted / series);
    INFO("phi " << c.phi << ", n " << c.n << ": true / quoted " << ratio << ", outside 2 errors "
                << double(outside) / series);
    CHECK(ratio > 0.9);
    CHECK(ratio < 1.1);
    CHECK(double(outside) / series <= c.outside_2_at_most);
  }
}

TEST_CASE("an error whose blocking curve still rises is not passed off as resolved", "[statistics]") {
  // White noise plus a slow mode (fill_ar1's kSlowMode): the lag-1 correlation is small, so the
  // M-test stops early while the blocking curve still rises for tens of values. Over 2000 values
  // the slow mode is long resolved (tau_slow = 9.5): resolved errors must be right to within
  // their own ~13% (blocking at the M-test level: 1.22 times too small, resolved all the same).
  // Over 200 values it cannot be: most errors must say so, and what is quoted must still come
  // within 20% of the truth on average (the M-test level: 1.7 times too small, 77% "resolved").
  struct Case {
    std::size_t n;
    double resolved_at_most, ratio_at_most;
  };
  for (const Case c : {Case{2000, 1.0, 1.1}, Case{200, 0.5, 1.2}}) {
    Rng rng(31 + c.n);
    const int series = 2000;
    std::vector<double> x(c.n);
    double quoted = 0, quoted_resolved = 0;
    int resolved = 0;
    for (int s = 0; s < series; ++s) {
      fill_ar1(rng, kSlowMode, x);
      const Estimate e = blocked_mean(x);
      quoted += e.error;
      if (e.resolved) {
        ++resolved;
        quoted_resolved += e.error;
      }
    }
    const double truth = true_error(kSlowMode, c.n);
    INFO("n " << c.n << ": resolved " << double(resolved) / series << ", true / quoted " << truth / (quoted / series)
              << ", among the resolved " << truth / (quoted_resolved / resolved));
    CHECK(double(resolved) / series <= c.resolved_at_most);
    CHECK(truth / (quoted / series) < c.ratio_at_most);
    if (c.n == 2000) CHECK(truth / (quoted_resolved / resolved) < c.ratio_at_most);
  }
  // AR(1) with phi = 0.95 over 2000 values (tau = 19.5, the plateau needs blocks of ~100 and
  // has at most 20): the M-test level called 60% of them resolved, 1.45 times too small.
  Rng rng(41);
  std::vector<double> x(2000);
  double quoted_resolved = 0;
  int resolved = 0;
  for (int s = 0; s < 2000; ++s) {
    fill_ar1(rng, 0.95, x);
    const Estimate e = blocked_mean(x);
    if (e.resolved) {
      ++resolved;
      quoted_resolved += e.error;
    }
  }
  REQUIRE(resolved > 0);
  INFO("resolved " << resolved / 2000.0 << ", true / quoted among them " << true_error(0.95, 2000) / (quoted_resolved / resolved));
  CHECK(true_error(0.95, 2000) / (quoted_resolved / resolved) < 1.2);
}

TEST_CASE("the integrated autocorrelation time of AR(1) series, and its error", "[statistics]") {
  // tau_int = (1 + phi) / (2 (1 - phi)): 1.5 and 9.5. Over 200 series of 10^4 values the mean
  // estimate is good to ~1% (each scatters by sqrt(2 (2W + 1) / n) ~ 10-20%); the window's
  // truncation and the mean's bias correction leave ~2%: within 5%. The quoted tau_error must
  // match the estimates' scatter to within a third (Madras and Sokal's formula is asymptotic).
  for (const double phi : {0.5, 0.9}) {
    Rng rng(50 + static_cast<std::uint64_t>(10 * phi));
    const int series = 200;
    std::vector<double> x(10000);
    double sum = 0, sum2 = 0, quoted = 0;
    int agree = 0;
    for (int s = 0; s < series; ++s) {
      fill_ar1(rng, phi, x);
      const Estimate e = blocked_mean(x);
      sum += e.tau;
      sum2 += e.tau * e.tau;
      quoted += e.tau_error;
      agree += e.errors_agree;
      CHECK(e.error == std::max(e.blocking_error, e.autocorrelation_error));
      CHECK(e.autocorrelation_error == Approx(std::sqrt(2 * e.tau * naive_mean(x).error * naive_mean(x).error)).epsilon(0.01));
    }
    const double tau = (1 + phi) / (2 * (1 - phi)), mean = sum / series;
    const double scatter = std::sqrt(sum2 / series - mean * mean);
    INFO("phi " << phi << ": tau " << mean << " (exact " << tau << "), scatter " << scatter << ", quoted error "
                << quoted / series << ", errors agree in " << agree << " of " << series);
    CHECK(mean == Approx(tau).epsilon(0.05));
    CHECK(quoted / series > 0.67 * scatter);
    CHECK(quoted / series < 1.5 * scatter);
    // Both estimates right: they disagree beyond twice their uncertainty rarely (<~5%).
    CHECK(agree >= 0.9 * series);
  }
}

TEST_CASE("the drift test refuses 1% of steady series and most drifting ones", "[statistics]") {
  // Under steadiness each series is refused with probability 1% (the t-distribution of the
  // halves' difference over its error): of 2000, 20 +- 4.5; 30 (1.5%) is 2.2 SDs above, and
  // the 8000 together 80 +- 9, at most 96 (1.2%). The halves' blocked errors at 4 of them
  // refused 1.9% and 4.6% of 200-value series (phi 0.8, 0.9) and 2.0% of 500 values (phi 0.9).
  int refused_all = 0;
  for (const double phi : {0.8, 0.9})
    for (const std::size_t n : {200, 500}) {
      Rng rng(60 + n + static_cast<std::uint64_t>(10 * phi));
      std::vector<double> x(n);
      int refused = 0;
      for (int s = 0; s < 2000; ++s) {
        fill_ar1(rng, phi, x);
        refused += !halves_agree(x);
      }
      INFO("phi " << phi << ", n " << n << ": refused " << refused << " of 2000");
      CHECK(refused <= 30);
      refused_all += refused;
    }
  CHECK(refused_all <= 96);
  // Power: a linear drift whose halves differ by D standard errors of that difference. Were the
  // error known exactly, P(|N(D, 1)| > 2.58) = 0.92 at D = 4 and 1.00 at D = 6; its own
  // uncertainty (about 60 degrees of freedom at phi 0.8 and 2000 values) costs a little.
  for (const double D : {4.0, 6.0}) {
    Rng rng(70 + static_cast<std::uint64_t>(D));
    const std::size_t n = 2000;
    const double slope = D * std::sqrt(2.0) * true_error(0.8, n / 2) / (n / 2.0);
    std::vector<double> x(n);
    int caught = 0;
    for (int s = 0; s < 1000; ++s) {
      fill_ar1(rng, 0.8, x);
      for (std::size_t k = 0; k < n; ++k) x[k] += slope * k;
      caught += !halves_agree(x);
    }
    INFO("a drift of " << D << " standard errors: refused " << caught << " of 1000");
    CHECK(caught >= (D == 4.0 ? 800 : 950));
  }
}

TEST_CASE("a constant or round-off series is steady with error 0", "[statistics]") {
  // An elastic static box: E* constant, or constant to round-off (random, or drifting by
  // 1e-13 over the run as the energy's rounding accumulates).
  Rng rng(80);
  std::vector<double> constant(400, 1.5), jitter(400), creep(400);
  for (std::size_t k = 0; k < jitter.size(); ++k) {
    jitter[k] = 1.5 * (1 + 1e-15 * rng.normal());
    creep[k] = 1.5 + 1e-13 * k / creep.size();
  }
  for (const auto* series : {&constant, &jitter, &creep}) {
    const Estimate e = blocked_mean(*series);
    CHECK(e.mean == Approx(1.5).epsilon(1e-12));
    CHECK(e.error == 0);
    CHECK(e.resolved);
    CHECK_FALSE(e.flagged());
    CHECK(std::isfinite(e.tau));
    CHECK(std::isfinite(e.tau_error));
    CHECK(halves_agree(*series));
    CHECK(halves_agree(*series, 4.0));
    CHECK(drift_test(*series).p == 1);
  }
  // Short, too: fewer than 16 values.
  CHECK(halves_agree(std::vector<double>(creep.begin(), creep.begin() + 10)));
  CHECK(blocked_mean(std::vector<double>(creep.begin(), creep.begin() + 10)).error == 0);
  // But a straight line with a real slope is the plainest drift there is.
  std::vector<double> ramp(400);
  for (std::size_t k = 0; k < ramp.size(); ++k) ramp[k] = 1.5 + 1e-3 * k;
  CHECK_FALSE(halves_agree(ramp));
  CHECK_FALSE(halves_agree(ramp, 4.0));
}

TEST_CASE("an unresolved error says why", "[statistics]") {
  Rng rng(90);
  std::vector<double> white(4096), slow(4096);
  for (auto& v : white) v = rng.normal();
  fill_ar1(rng, 0.999, slow);
  const Estimate w = blocked_mean(white);
  REQUIRE(w.resolved);
  CHECK(w.unresolved_reason().empty());
  const Estimate s = blocked_mean(slow);
  REQUIRE_FALSE(s.resolved);
  CHECK_FALSE(s.unresolved_reason().empty());
  CHECK(blocked_mean(std::vector<double>(white.begin(), white.begin() + 10)).unresolved_reason() ==
        "too few values to block");
}

TEST_CASE("blocked_mean_resolved is blocked_mean's resolved, on series that pass and fail each part", "[statistics]") {
  Rng rng(11);
  int resolved = 0, refused = 0;
  for (double phi : {0.0, 0.5, 0.9, 0.99, 0.999})
    for (std::size_t n : {10, 16, 100, 1000, 3000, 20000}) {
      std::vector<double> x(n);
      fill_ar1(rng, phi, x);
      INFO("phi " << phi << ", n " << n);
      const bool expected = blocked_mean(x).resolved;
      CHECK(blocked_mean_resolved(x) == expected);
      (expected ? resolved : refused)++;
    }
  std::vector<double> constant(100, 0.25);
  CHECK(blocked_mean_resolved(constant));  // round-off spread: exact
  CHECK(resolved > 5);
  CHECK(refused > 5);
}

TEST_CASE("chi-square quantiles match the tables, down to one degree of freedom", "[statistics]") {
  // Abramowitz and Stegun, table 26.8.
  CHECK(chi2_quantile(0.025, 1) == Approx(0.000982069).epsilon(1e-5));
  CHECK(chi2_quantile(0.975, 1) == Approx(5.023886).epsilon(1e-6));
  CHECK(chi2_quantile(0.025, 2) == Approx(0.0506356).epsilon(1e-6));
  CHECK(chi2_quantile(0.975, 9) == Approx(19.022768).epsilon(1e-6));
  CHECK(chi2_quantile(0.025, 39) == Approx(23.654324).epsilon(1e-6));
  CHECK(chi2_quantile(0.975, 39) == Approx(58.120060).epsilon(1e-6));
}

TEST_CASE("replicas: the mean of their means, an error from their scatter, and how far the quoted errors fall short",
          "[statistics]") {
  // Three replicas quoting 0.5 each, their means 1, 2, 3: scatter 1, error 1 / sqrt(3); the
  // quoted errors are half the scatter, and two degrees of freedom leave that wide open.
  const std::vector<double> means = {1, 2, 3}, errors = {0.5, 0.5, 0.5};
  const ReplicaEstimate r = replica_estimate(means, errors);
  CHECK(r.replicas == 3);
  CHECK(r.mean == Approx(2.0));
  CHECK(r.scatter == Approx(1.0));
  CHECK(r.error == Approx(1 / std::sqrt(3.0)));
  CHECK(r.quoted == Approx(0.5));
  CHECK(r.ratio == Approx(2.0));
  CHECK(r.ratio_low == Approx(2.0 * std::sqrt(2 / 7.377759)).epsilon(1e-6));
  CHECK(r.ratio_high == Approx(2.0 * std::sqrt(2 / 0.0506356)).epsilon(1e-5));
  CHECK(replica_estimate(std::vector<double>{1.0}, std::vector<double>{0.1}).error == 0);  // one run: no scatter

  // 40 replicas of 2000 values of an AR(1) series (tau = 9.5): their blocked errors are honest
  // (this set: ratio 0.89, 0.73-1.15), so the interval holds 1. At 500 values the same seeds
  // give 0.77: the larger of the two errors errs high on short series.
  std::mt19937_64 rng(7);
  std::normal_distribution<double> noise(0.0, 1.0);
  std::vector<double> m, e;
  for (int k = 0; k < 40; ++k) {
    std::vector<double> x(2000);
    double v = noise(rng) / std::sqrt(1 - 0.9 * 0.9);
    for (double& xi : x) xi = v = 0.9 * v + noise(rng);
    const Estimate est = blocked_mean(x);
    m.push_back(est.mean);
    e.push_back(est.error);
  }
  const ReplicaEstimate ar = replica_estimate(m, e);
  CHECK(ar.ratio_low < 1.0);
  CHECK(ar.ratio_high > 1.0);
}
