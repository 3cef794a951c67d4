#pragma once
// Means with honest error bars from correlated series (per-cycle means of a run).
#include <cstddef>
#include <span>
#include <vector>

namespace shaker {

struct Estimate {
  double mean = 0;
  double error = 0;      // standard error of the mean
  std::size_t count = 0; // values averaged
  int block_level = 0;   // blocking transformations applied before the plateau
};

// Flyvbjerg-Petersen blocking: the standard error is read at the first blocking level where
// it stops growing (within its own uncertainty); too short a series falls back to the largest
// estimate over the levels that still have at least 8 blocks.
Estimate blocked_mean(std::span<const double> values);

// Plain mean and naive standard error (uncorrelated values).
Estimate naive_mean(std::span<const double> values);

// True when the two halves of the series agree within `sigmas` combined blocked errors.
bool halves_agree(std::span<const double> values, double sigmas);

// First index c such that the running mean over [c', c' + window) stays within tolerance of
// `steady` for every c' >= c; values.size() when it never does.
std::size_t settle_index(std::span<const double> values, std::size_t window, double steady, double tolerance);

// MSER (White 1997): the truncation d <= n/2 that minimises sum_{k>=d} (x_k - mean_d)^2 / (n - d)^2,
// i.e. the warm-up to discard so that what remains has the smallest standard error. Candidates
// are multiples of `batch`.
std::size_t mser_truncation(std::span<const double> values, std::size_t batch = 5);

}  // namespace shaker
