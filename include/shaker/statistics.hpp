#pragma once
// Means with honest error bars from correlated series (per-cycle means of a run).
#include <cstddef>
#include <span>
#include <string_view>
#include <vector>

namespace shaker {

// One level of the blocking transformation: blocks of `block` consecutive values.
struct BlockLevel {
  std::size_t block = 1, blocks = 0;
  double error = 0;  // the standard error of the mean that these blocks give
};

// A mean and its standard error from two estimates of the same thing: Flyvbjerg-Petersen
// blocking and the integrated autocorrelation time. The quoted error is the larger of the two.
struct Estimate {
  double mean = 0;
  double error = 0;      // standard error of the mean: max(blocking_error, autocorrelation_error)
  std::size_t count = 0; // values averaged
  int block_level = 0;   // the blocking level whose error blocking_error is
  std::size_t blocks = 0;  // blocks at that level

  // Blocking: the largest error from Jonsson's M-test level over every level with at least
  // kResolvedBlocks blocks (and on to the plateau if the curve rises past them).
  double blocking_error = 0;
  // The autocorrelation sum (Geyer's initial monotone sequence, to lag `window`):
  // autocorrelation_error = sqrt(2 tau var / count), tau in values (cycles), 0.5 for
  // uncorrelated values, tau_error its statistical error (Madras and Sokal).
  double autocorrelation_error = 0;
  double tau = 0.5, tau_error = 0;
  std::size_t window = 0;

  // What `resolved` is made of (see unresolved_reason()).
  bool plateau = false;        // blocking: a plateau with >= kResolvedBlocks blocks, no level after it rising
  bool window_found = false;   // the autocorrelation sum ended before count / 8
  bool window_short = false;   // ... and early enough that autocorrelation_error is known to 20%
  bool errors_agree = true;    // the two errors within twice their combined uncertainty
  // All four: the error is known to about 13-20% and the series is long against its
  // correlation time. If not, the error is a lower bound at best, and is reported as such.
  bool resolved = false;
  // Every level's error (empty below 16 values): where the curve still rises past block_level,
  // the series is short against a slow correlation and the error is an underestimate.
  std::vector<BlockLevel> curve;
  bool flagged() const { return error > 0 && !resolved; }  // an error to mark as not resolved
  // Why the error is not resolved ("" when it is), for a note beside the number.
  std::string_view unresolved_reason() const;
};
inline constexpr std::size_t kResolvedBlocks = 32;

// The mean of `values` and its error as described at Estimate. Fewer than 16 values get the
// naive error, unresolved. A series whose spread is round-off (standard deviation at most
// 1e-12 of its largest |value|, or zero) gets error 0, resolved: its mean is exact.
Estimate blocked_mean(std::span<const double> values);
// blocked_mean(values).resolved, without the autocorrelation sum when blocking finds no plateau.
bool blocked_mean_resolved(std::span<const double> values);

// Plain mean and naive standard error (uncorrelated values).
Estimate naive_mean(std::span<const double> values);

// The drift test: do the two halves of the series have the same mean? The difference of the
// halves' means is compared with its standard error under steadiness, twice the error of the
// whole series' mean after a straight line through it is removed (the halves of a steady
// series are positively correlated or independent, so twice is an upper bound; the line lets a
// drift show in the difference without also inflating the error that judges it). The error's
// own uncertainty makes the ratio Student's t with `dof` = count / (2 window + 1) degrees of
// freedom (Madras and Sokal), if the autocorrelation sum ended and blocking found a plateau;
// otherwise the error may be short by a factor the data cannot tell, and `dof` = 2 refuses
// only gross drifts. A round-off series is steady; a straight line with a slope is not.
struct DriftTest {
  double first = 0, second = 0;  // the halves' means
  double error = 0;              // standard error of second - first if the series is steady
  double dof = 0;                // degrees of freedom of that error
  double p = 1;                  // two-sided chance that a steady series shows so large a difference
  bool steady = true;            // p >= the refusal rate
};
// Steady series refused: 1% nominal. Measured over 2000 series each (+-0.22%): 0.05-1.05% of
// AR(1) series of 200-10^4 values (tau 1.5-19.5); a fast series with a small slow mode refuses
// 2-3% at 200-500 values, where a quiet stretch of the slow mode cannot be told from none.
inline constexpr double kDriftRefusalRate = 0.01;
DriftTest drift_test(std::span<const double> values, double refusal_rate = kDriftRefusalRate);

// drift_test(values).steady.
bool halves_agree(std::span<const double> values);
// True when the halves differ by at most `sigmas` of drift_test's error (or the series is
// round-off): a fixed threshold, without the t-distribution's allowance for that error's own
// uncertainty; halves_agree(values) is the calibrated test.
bool halves_agree(std::span<const double> values, double sigmas);

// First index c such that the running mean over [c', c' + window) stays within tolerance of
// `steady` for every c' >= c; values.size() when it never does.
std::size_t settle_index(std::span<const double> values, std::size_t window, double steady, double tolerance);

// The window for settle_index that noise cannot fool: `window`, doubled until a mean over it
// scatters by at most a quarter of the tolerance, so that noise alone strays past the
// tolerance only as a 4-sigma event. A w-value mean of a steady part of n values whose mean
// has standard error e scatters by about e sqrt(n / w) (less for w below the correlation time,
// so this errs long). 0 when the steady part would hold fewer than 4 such windows: too noisy.
std::size_t settle_window(std::size_t n, double mean_error, std::size_t window, double tolerance);

// Independent replicas of one state (runs that differ only in their seed): the mean of their
// means, its error from their scatter, which no correlation within a run can hide, and the
// ratio of that scatter to the mean error the runs quote, with its 95% interval: near 1 the
// runs' own errors can be trusted at this state; well above 1 they are too small (a slow mode
// no single run resolves) and `error` is the one to quote. Needs 2 or more replicas.
struct ReplicaEstimate {
  std::size_t replicas = 0;
  double mean = 0;
  double error = 0;         // scatter / sqrt(replicas)
  double scatter = 0;       // standard deviation of the replicas' means
  double quoted = 0;        // the mean of the errors the replicas quote
  double ratio = 0;         // scatter / quoted (0 when nothing is quoted)
  double ratio_low = 0, ratio_high = 0;  // its 95% interval, from chi^2 with replicas - 1 degrees
};
ReplicaEstimate replica_estimate(std::span<const double> means, std::span<const double> errors);

// The p-quantile of chi^2 with k degrees of freedom (from the incomplete gamma function, to
// about 1e-14 relative).
double chi2_quantile(double p, int k);

// MSER (White 1997): the truncation d <= n/2 that minimises sum_{k>=d} (x_k - mean_d)^2 / (n - d)^2,
// i.e. the warm-up to discard so that what remains has the smallest standard error. Candidates
// are multiples of `batch`.
std::size_t mser_truncation(std::span<const double> values, std::size_t batch = 5);

}  // namespace shaker
