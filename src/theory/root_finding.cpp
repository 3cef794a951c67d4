// Bracketing root finders: Brent's method (inverse quadratic / secant steps, safeguarded by
// bisection so the bracket always shrinks) and a geometric bracket search for positive unknowns.
#include <cmath>
#include <utility>

#include <fmt/format.h>

#include "shaker/theory.hpp"

namespace shaker::theory {

namespace {
constexpr int max_brent_evaluations = 500;
constexpr int max_bracket_steps = 2000;

bool opposite_or_zero(double fa, double fb) { return (fa <= 0.0 && fb >= 0.0) || (fa >= 0.0 && fb <= 0.0); }
}  // namespace

Root brent_root(const std::function<double(double)>& f, double lo, double hi, double rel_tol) {
  Root root;
  if (!(std::isfinite(lo) && std::isfinite(hi))) {
    root.message = "root bracket is not finite";
    return root;
  }
  // a: contrapoint, b: best estimate so far, c: previous b, d: the b before that.
  double a = lo, b = hi;
  double fa = f(a), fb = f(b);
  root.evaluations = 2;
  if (std::isnan(fa) || std::isnan(fb) || !opposite_or_zero(fa, fb)) {
    root.message = fmt::format("no sign change on [{:g}, {:g}] (f = {:g}, {:g})", lo, hi, fa, fb);
    return root;
  }
  if (std::abs(fa) < std::abs(fb)) {
    std::swap(a, b);
    std::swap(fa, fb);
  }
  double c = a, fc = fa, d = a;
  bool last_was_bisection = true;
  while (root.evaluations < max_brent_evaluations) {
    const double tol = rel_tol * std::abs(b) + 4.0 * std::numeric_limits<double>::denorm_min();
    if (fb == 0.0 || std::abs(b - a) <= tol) {
      root.found = true;
      root.x = b;
      return root;
    }
    double s;
    if (fa != fc && fb != fc) {  // inverse quadratic interpolation through (a, b, c)
      s = a * fb * fc / ((fa - fb) * (fa - fc)) + b * fa * fc / ((fb - fa) * (fb - fc)) +
          c * fa * fb / ((fc - fa) * (fc - fb));
    } else {  // secant through (a, b)
      s = b - fb * (b - a) / (fb - fa);
    }
    // Take a bisection step whenever the interpolated point is outside [(3a+b)/4, b] or the
    // steps are not shrinking fast enough; this bounds the work by about that of bisection.
    const double quarter = (3.0 * a + b) / 4.0;
    const bool outside = !((s > std::min(quarter, b)) && (s < std::max(quarter, b)));
    const bool slow = last_was_bisection ? std::abs(s - b) >= 0.5 * std::abs(b - c)
                                         : std::abs(s - b) >= 0.5 * std::abs(c - d);
    const bool tiny = last_was_bisection ? std::abs(b - c) < tol : std::abs(c - d) < tol;
    if (outside || slow || tiny || !std::isfinite(s)) {
      s = 0.5 * (a + b);
      last_was_bisection = true;
    } else {
      last_was_bisection = false;
    }
    const double fs = f(s);
    ++root.evaluations;
    if (std::isnan(fs)) {
      root.message = fmt::format("residual is NaN at {:g}", s);
      return root;
    }
    d = c;
    c = b;
    fc = fb;
    if (opposite_or_zero(fa, fs)) {
      b = s;
      fb = fs;
    } else {
      a = s;
      fa = fs;
    }
    if (std::abs(fa) < std::abs(fb)) {
      std::swap(a, b);
      std::swap(fa, fb);
    }
  }
  root.message = fmt::format("Brent did not converge in {} evaluations", max_brent_evaluations);
  return root;
}

Root bracket_and_solve(const std::function<double(double)>& f, double lo, double hi, double rel_tol,
                       double x_min, double x_max) {
  constexpr double widen = 2.0;
  double f_lo = f(lo), f_hi = f(hi);
  int evaluations = 2;
  for (int step = 0; step < max_bracket_steps && !opposite_or_zero(f_lo, f_hi); ++step) {
    if (std::isnan(f_lo) || std::isnan(f_hi)) break;
    const bool can_lower = lo / widen >= x_min, can_raise = hi * widen <= x_max;
    if (!can_lower && !can_raise) break;
    // Move the end whose residual is smaller in size: the root is likelier on that side.
    if (can_raise && (!can_lower || std::abs(f_hi) <= std::abs(f_lo))) {
      lo = hi;
      f_lo = f_hi;
      hi *= widen;
      f_hi = f(hi);
    } else {
      hi = lo;
      f_hi = f_lo;
      lo /= widen;
      f_lo = f(lo);
    }
    ++evaluations;
  }
  if (!opposite_or_zero(f_lo, f_hi)) {
    Root none;
    none.evaluations = evaluations;
    none.message = fmt::format("no sign change of the residual found in [{:g}, {:g}]", x_min, x_max);
    return none;
  }
  Root root = brent_root(f, lo, hi, rel_tol);
  root.evaluations += evaluations;
  return root;
}

}  // namespace shaker::theory
