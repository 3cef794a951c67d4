#include "run/schedule.hpp"

#include <cmath>

#include <fmt/format.h>

#include "shaker/statistics.hpp"

namespace shaker {

ScheduleSpec ScheduleSpec::of(const Scene& s) {
  ScheduleSpec spec;
  spec.equilibration_cycles = s.equilibration_cycles;
  spec.averaging_cycles = s.averaging_cycles;
  spec.collisions_per_sphere = s.collisions_per_sphere;
  spec.min_averaging_cycles = s.min_averaging_cycles;
  spec.until_resolved = s.until_resolved;
  spec.target_error = s.target_error;
  spec.max_cycles = s.max_cycles;
  spec.window = s.equilibration_window;
  spec.n = s.n;
  return spec;
}

namespace {

// What the warm-up watches: E* and the x-energy fraction, and the virial pressure, in which a
// dense state's structure shows itself still forming when the energies look settled.
constexpr const char* kWarmupColumns[] = {"E", "x_fraction", "Z_virial"};

// Do the last 2W cycles show no drift in the warm-up columns (3 sigma, naive errors)?
bool window_steady(const CycleTable& table, std::size_t w) {
  for (const char* q : kWarmupColumns) {
    const auto v = table.column(q);
    const std::span<const double> all(v);
    const Estimate a = naive_mean(all.subspan(v.size() - 2 * w, w));
    const Estimate b = naive_mean(all.subspan(v.size() - w, w));
    if (std::abs(a.mean - b.mean) > 3.0 * std::hypot(a.error, b.error)) return false;
  }
  return true;
}

// Are the errors of E* and Gamma over the averaging cycles resolved (a plateau, and the
// autocorrelation time well inside the series)? If not they are lower bounds at best.
bool errors_resolved(const CycleTable& table, long start) {
  for (const char* q : {"E", "Gamma"}) {
    const auto v = table.column(q);
    if (!blocked_mean_resolved(std::span<const double>(v).subspan(static_cast<std::size_t>(start)))) return false;
  }
  return true;
}

// Do the first averaged cycles still carry the warm-up? The means of the first W, 2W and 4W
// (as far as the first half reaches) are each compared with the second half's, at
// kLeadingSigmas, with errors from the second half's variance and autocorrelation time (a
// transient's tail inside the reference would inflate them). In a dense state the structure
// (the virial pressure) and with it E* settle over 100-200 cycles while 20-cycle windows of E*
// and the x fraction look steady from the first 40, and MSER, which trades bias for length,
// keeps the tail of that transient: 40 seeds of Table 1's run 10 averaged 16.11 in their first
// 50 cycles against 16.17 in the rest.
constexpr double kLeadingSigmas = 2.5;

bool leading_transient(const CycleTable& table, long start, long W) {
  const long averaged = static_cast<long>(table.size()) - start;
  for (const char* q : kWarmupColumns) {
    const auto v = table.column(q);
    const auto series = std::span<const double>(v).subspan(static_cast<std::size_t>(start));
    const Estimate reference = blocked_mean(series.subspan(series.size() / 2));
    if (!(reference.error > 0)) continue;
    const double spread = reference.error * std::sqrt(static_cast<double>(reference.count));  // sigma sqrt(2 tau)
    for (long lead = W; 2 * lead <= averaged / 2 && lead <= 4 * W; lead *= 2) {
      const double lead_error = spread / std::sqrt(static_cast<double>(lead));
      const double lead_mean = naive_mean(series.first(static_cast<std::size_t>(lead))).mean;
      if (std::abs(lead_mean - reference.mean) > kLeadingSigmas * std::hypot(lead_error, reference.error)) return true;
    }
  }
  return false;
}

void begin(ScheduleStep& step, long cycle) {
  step.state.phase = RunPhase::Averaging;
  step.state.averaging_began = true;
  step.state.averaging_start = cycle;
  step.begin_averaging = true;
}

}  // namespace

ScheduleStep next_step(const ScheduleSpec& spec, const CycleTable& table, ScheduleState state) {
  ScheduleStep step{std::move(state)};
  ScheduleState& st = step.state;
  const long done = static_cast<long>(table.size());
  const bool automatic = spec.equilibration_cycles < 0;
  const long W = static_cast<long>(spec.window);
  if (st.phase == RunPhase::Done) return step;
  if (st.phase == RunPhase::Equilibrating) {
    bool start = false;
    if (!automatic) start = done >= spec.equilibration_cycles;
    else if (done >= 2 * W && done % W == 0) start = window_steady(table, static_cast<std::size_t>(W));
    if (!start && done >= spec.max_cycles) {
      st.never_steady = true;
      st.note = fmt::format("E*, the x-energy fraction or the virial pressure still drift after {} cycles (schedule.max_cycles): "
                            "no steady-state mean is reported", done);
      st.phase = RunPhase::Done;
    }
    if (start) begin(step, done);
    return step;
  }
  const long averaged = done - st.averaging_start;
  const CollisionCounts gained = table.counts_before(static_cast<std::size_t>(done)) -
                                 table.counts_before(static_cast<std::size_t>(st.averaging_start));
  const double pair_per_sphere = 2.0 * gained.pair / static_cast<double>(spec.n);
  bool finished = false;
  if (spec.averaging_cycles > 0) finished = averaged >= spec.averaging_cycles;
  else if (spec.collisions_per_sphere > 0)
    // Enough cycles too, for the errors and the drift test to mean something: an automatic run
    // averages on (looking every W cycles) until the errors of E* and Gamma are resolved.
    finished = pair_per_sphere >= spec.collisions_per_sphere && averaged >= spec.min_averaging_cycles &&
               (!spec.until_resolved || (averaged % W == 0 && errors_resolved(table, st.averaging_start)));
  else if (spec.target_error > 0) {
    if (averaged >= 2 * W && averaged % W == 0) {
      const auto E = table.column("E");
      const Estimate est = blocked_mean(std::span<const double>(E).subspan(static_cast<std::size_t>(st.averaging_start)));
      finished = est.resolved && est.error < spec.target_error * std::abs(est.mean);
    }
  } else {
    finished = averaged >= 200;
  }
  if (!finished && done >= spec.max_cycles && (spec.collisions_per_sphere > 0 || spec.target_error > 0)) {
    st.note = fmt::format("the averaging target (or resolved errors of E* and Gamma) was not reached within "
                          "schedule.max_cycles = {}", spec.max_cycles);
    finished = true;
  }
  if (finished && automatic && done < spec.max_cycles) {
    // The window test can pass on a slow, noisy rise: let MSER decide how much warm-up the
    // whole record shows, and if that reaches into the averaging, average afresh; else move
    // on by W while the first averaged cycles differ from the second half.
    std::size_t d = 0;
    for (const char* q : kWarmupColumns) d = std::max(d, mser_truncation(table.column(q)));
    if (static_cast<long>(d) > st.averaging_start) {
      begin(step, static_cast<long>(d));
      ++st.restarts;
      finished = false;
    } else if (leading_transient(table, st.averaging_start, W)) {
      begin(step, st.averaging_start + W);
      ++st.restarts;
      finished = false;
    }
  }
  if (finished) st.phase = RunPhase::Done;
  return step;
}

}  // namespace shaker
