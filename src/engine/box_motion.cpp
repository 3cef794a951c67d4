#include "shaker/box_motion.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace shaker {

namespace {
constexpr double kTwoPi = 2.0 * std::numbers::pi;
// Beyond this many cycles ahead an exit is reported as never (a sphere at rest in the box frame).
constexpr double kHorizon = 1e12;
}  // namespace

BoxMotion::BoxMotion(ShakerLaw law, double lambda, double phase)
    : law_(law), lambda_(lambda), phase_(phase - std::floor(phase)) {}

double BoxMotion::phase_of(double t) const {
  const double s = t + phase_;
  return s - std::floor(s);
}

double BoxMotion::X(double t) const {
  switch (law_) {
    case ShakerLaw::Sawtooth: {
      const double s = phase_of(t);
      if (s < 0.25) return lambda_ * 4.0 * s;
      if (s < 0.75) return lambda_ * (2.0 - 4.0 * s);
      return lambda_ * (4.0 * s - 4.0);
    }
    case ShakerLaw::Sine: return lambda_ * std::sin(kTwoPi * phase_of(t));
    case ShakerLaw::None: break;
  }
  return 0.0;
}

double BoxMotion::V(double t) const {
  switch (law_) {
    case ShakerLaw::Sawtooth: {
      const double s = phase_of(t);
      return (s >= 0.25 && s < 0.75) ? -4.0 * lambda_ : 4.0 * lambda_;
    }
    case ShakerLaw::Sine: return kTwoPi * lambda_ * std::cos(kTwoPi * phase_of(t));
    case ShakerLaw::None: break;
  }
  return 0.0;
}

double BoxMotion::wall_speed() const {
  switch (law_) {
    case ShakerLaw::Sawtooth: return 4.0 * lambda_;
    case ShakerLaw::Sine: return kTwoPi * lambda_;
    case ShakerLaw::None: break;
  }
  return 0.0;
}

double BoxMotion::integral_V_power(int k, double t0, double t1) const {
  if (!moves()) return 0.0;
  const double span = t1 - t0, top = wall_speed();
  const double top_k = std::pow(top, k);
  if (law_ == ShakerLaw::Sawtooth) {
    const double up = time_faster_than(0.0, t0, t1);  // the time at V = +top
    return top_k * (k % 2 == 0 ? span : 2.0 * up - span);
  }
  // Sine: V = top cos(theta), theta = 2 pi s; the antiderivatives of cos^k in theta, whose
  // periodic parts are evaluated at the phases and whose linear parts at the span.
  const double a = kTwoPi * phase_of(t0), b = kTwoPi * phase_of(t1), turn = kTwoPi * span;
  double integral = 0.0;  // of cos^k(theta) d theta
  switch (k) {
    case 1: integral = std::sin(b) - std::sin(a); break;
    case 2: integral = turn / 2.0 + (std::sin(2.0 * b) - std::sin(2.0 * a)) / 4.0; break;
    case 3: integral = std::sin(b) - std::pow(std::sin(b), 3) / 3.0 - std::sin(a) + std::pow(std::sin(a), 3) / 3.0; break;
    case 4:
      integral = 3.0 * turn / 8.0 + (std::sin(2.0 * b) - std::sin(2.0 * a)) / 4.0 +
                 (std::sin(4.0 * b) - std::sin(4.0 * a)) / 32.0;
      break;
    default: return std::nan("");
  }
  return top_k * integral / kTwoPi;
}

double BoxMotion::time_faster_than(double c, double t0, double t1) const {
  const double span = t1 - t0, top = wall_speed();
  if (c >= top) return 0.0;
  if (c < -top) return span;
  if (!moves()) return 0.0 > c ? span : 0.0;
  if (law_ == ShakerLaw::Sawtooth) {
    // V is +-top, and X moves by +-top per unit time: the time at +top follows from X alone.
    return 0.5 * (span + (X(t1) - X(t0)) / top);
  }
  // Sine: V > c on the arc |2 pi s| < a (mod 2 pi) with a = acos(c / top); `arc` measures it
  // from phase 0 up to a phase angle theta >= 0.
  const double a = std::acos(c / top);
  auto arc = [&](double theta) {
    const double turns = std::floor(theta / kTwoPi), r = theta - kTwoPi * turns;
    return turns * 2.0 * a + std::min(r, a) + std::max(0.0, r - (kTwoPi - a));
  };
  const double theta0 = kTwoPi * phase_of(t0);
  return (arc(theta0 + kTwoPi * span) - arc(theta0)) / kTwoPi;
}

Exit BoxMotion::first_exit(double x0, double v, double t0, double lo, double hi) const {
  if (!moves()) return linear_exit(x0, v, t0, lo, hi);
  return law_ == ShakerLaw::Sawtooth ? exit_sawtooth(x0, v, t0, lo, hi)
                                     : exit_sine(x0, v, t0, lo, hi);
}

// Segment by segment: between turning points the box velocity is constant, so xb is linear.
// X has period 1, so xb(t + 1) = xb(t) + v: after one whole cycle inside, skip as many whole
// cycles as cannot reach a bound, which keeps the cost O(1) for any amplitude.
Exit BoxMotion::exit_sawtooth(double x0, double v, double t0, double lo, double hi) const {
  double t = t0, x = x0;
  double cycle_start = t0, x_min = x0, x_max = x0;
  bool skipped = false;
  for (int segment = 0; segment < 16; ++segment) {
    const double s = phase_of(t);
    const double to_turn = s < 0.25 ? 0.25 - s : (s < 0.75 ? 0.75 - s : 1.25 - s);
    const double t_turn = t + to_turn;
    const double u = v - V(t);
    const Exit e = linear_exit(x, u, t, lo, hi);
    if (e.time < t_turn) return e;
    x += u * (t_turn - t);
    t = t_turn;
    x_min = std::min(x_min, x);
    x_max = std::max(x_max, x);
    if (!skipped && t - cycle_start >= 1.0) {
      // One whole cycle stayed inside [lo, hi]; the range moves by v per cycle.
      if (v == 0.0) return {};
      const double gap = v > 0 ? hi - x_max : x_min - lo;
      const double cycles = std::floor(gap / std::abs(v)) - 1.0;
      if (cycles > kHorizon) return {};
      if (cycles > 0) {
        t += cycles;
        x += v * cycles;
      }
      skipped = true;
    }
  }
  return {};  // unreachable for finite inputs: after the skip an exit comes within 3 cycles
}

// The sine shaker: in each half cycle the box velocity is monotone, so xb'(t) = v - V(t)
// changes sign at most once there; each monotone piece is bracketed and bisected.
Exit BoxMotion::exit_sine(double x0, double v, double t0, double lo, double hi) const {
  const double X0 = X(t0);
  auto xb = [&](double t) { return x0 + v * (t - t0) - (X(t) - X0); };
  // Already out and moving further out.
  const double u0 = v - V(t0);
  if (x0 >= hi && u0 > 0) return {t0, +1};
  if (x0 <= lo && u0 < 0) return {t0, -1};

  auto solve = [&](double a, double b, double level) {
    // xb - level changes sign on [a, b] and is monotone there.
    double fa = xb(a) - level;
    for (int k = 0; k < 200 && b - a > 1e-15 * std::max(1.0, std::abs(b)); ++k) {
      const double m = 0.5 * (a + b);
      const double fm = xb(m) - level;
      if ((fm > 0) == (fa > 0)) {
        a = m;
        fa = fm;
      } else {
        b = m;
      }
    }
    return b;
  };

  double t = t0, cycle_start = t0, x_min = x0, x_max = x0;
  bool skipped = false;
  for (int half = 0; half < 32; ++half) {
    const double s = phase_of(t);
    const double t_end = t + (s < 0.5 ? 0.5 - s : 1.0 - s);
    // Stationary point of xb in this half cycle, where V(t) = v.
    double pieces[3] = {t, t_end, t_end};
    int n_pieces = 1;
    const double w = kTwoPi * lambda_;
    if (std::abs(v) < w) {
      const double c = std::acos(v / w) / kTwoPi;  // V = v at phases c and 1 - c
      for (double ph : {c, 1.0 - c}) {
        const double ts = t + (ph - s);
        if (ts > t && ts < t_end) {
          pieces[1] = ts;
          n_pieces = 2;
        }
      }
    }
    for (int p = 0; p < n_pieces; ++p) {
      const double a = pieces[p], b = pieces[p + 1];
      const double xa = xb(a), xb_b = xb(b);
      if (xb_b > xa && xb_b >= hi && xa < hi + 1e-300) return {xa >= hi ? a : solve(a, b, hi), +1};
      if (xb_b < xa && xb_b <= lo && xa > lo - 1e-300) return {xa <= lo ? a : solve(a, b, lo), -1};
      x_min = std::min(x_min, xb_b);
      x_max = std::max(x_max, xb_b);
    }
    t = t_end;
    if (!skipped && t - cycle_start >= 1.0) {
      if (v == 0.0) return {};
      const double gap = v > 0 ? hi - x_max : x_min - lo;
      const double cycles = std::floor(gap / std::abs(v)) - 1.0;
      if (cycles > kHorizon) return {};
      if (cycles > 0) t += cycles;  // xb(t) follows from t directly
      skipped = true;
    }
  }
  return {};
}

}  // namespace shaker
