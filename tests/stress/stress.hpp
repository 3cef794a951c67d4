#pragma once
// What every stress run checks at each stop, and the statistics the tolerances come from.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <functional>
#include <vector>

#include "helpers.hpp"

namespace shaker::stress {

// Invariants of the state at time(): every number finite, every sphere inside the box (box
// frame along x: |x - X(t)| within [a, L - a], to 1e-9 sigma), the clock at the requested time.
// Returns false (after recording the failure) so that loops can stop at the first bad stop.
inline bool state_is_sane(const Simulation& sim, double requested_time) {
  const SystemConfig& c = sim.config();
  const double L = c.box_side, tol = 1e-9;
  const EnergySample e = sim.energies();
  std::vector<Vec3> r, v;
  sim.positions(r);
  sim.velocities(v);
  bool ok = sim.time() == requested_time && std::isfinite(e.total()) && std::isfinite(e.box_x);
  for (std::size_t i = 0; ok && i < r.size(); ++i) {
    ok = r[i].allFinite() && v[i].allFinite();
    const bool walled[3] = {!c.periodic_x, !c.periodic_yz, !c.periodic_yz};
    for (int d = 0; d < 3 && ok; ++d) {
      const double x = r[i][d] - (d == 0 ? e.box_x : 0.0);
      if (walled[d]) ok = x >= 0.5 - tol && x <= L - 0.5 + tol;
    }
    if (!ok) UNSCOPED_INFO("sphere " << i << " at " << r[i].transpose() << " v " << v[i].transpose() << ", X = " << e.box_x);
  }
  if (!ok) {
    UNSCOPED_INFO("time " << sim.time() << " (asked " << requested_time << "), E " << e.total());
    CHECK(ok);
  }
  return ok;
}

// Counts only grow, and the totals are the sums of their parts.
inline bool counts_consistent(const CollisionCounts& now, const CollisionCounts& before) {
  const bool grow = now.pair >= before.pair && now.wall_x_low >= before.wall_x_low &&
                    now.wall_x_high >= before.wall_x_high && now.wall_lateral >= before.wall_lateral &&
                    now.cell_crossings >= before.cell_crossings && now.stale >= before.stale;
  // Every x-wall hit is with the wall coming on or going off (the saw-tooth never stands still).
  const bool parts = now.oncoming + now.offgoing == now.wall_x_low + now.wall_x_high &&
                     now.tc_elastic <= now.pair && now.paper_double == 0;
  return grow && parts;
}

// Energy bookkeeping: the change of the total kinetic energy since t0 equals what the walls put
// in plus what pair collisions took out (accumulated event by event). A lost or doubled event
// breaks it. Round-off: each event adds ~1e-16 of the energies it moves.
inline bool energy_books_balance(const Simulation& sim, double total_energy_0) {
  const double n = static_cast<double>(sim.config().n);
  const double E = n * sim.energies().total();
  const auto& a = sim.accumulators();
  const double scale = E + total_energy_0 + std::abs(a.wall_energy) + std::abs(a.pair_energy);
  const double events = static_cast<double>(sim.counts().collisions()) + 1.0;
  const bool ok = std::abs(E - total_energy_0 - a.wall_energy - a.pair_energy) <= 1e-15 * std::sqrt(events) * 100 * scale;
  if (!ok) UNSCOPED_INFO("E " << E << " E0 " << total_energy_0 << " wall " << a.wall_energy << " pair " << a.pair_energy);
  return ok;
}

// Mean and Flyvbjerg-Petersen blocking standard error of a correlated series: the largest error
// over the blocking levels that keep at least 16 blocks (the plateau for correlated data).
struct Estimate1 {
  double mean = 0, error = 0;
};
inline Estimate1 blocked(std::vector<double> x) {
  Estimate1 out;
  for (double v : x) out.mean += v;
  out.mean /= static_cast<double>(x.size());
  while (x.size() >= 16) {
    double var = 0;
    for (double v : x) var += (v - out.mean) * (v - out.mean);
    const double n = static_cast<double>(x.size());
    out.error = std::max(out.error, std::sqrt(var / (n * (n - 1))));
    std::vector<double> half;
    for (std::size_t i = 0; i + 1 < x.size(); i += 2) half.push_back(0.5 * (x[i] + x[i + 1]));
    x.swap(half);
  }
  return out;
}

// Per-cycle means of `f` sampled `per_cycle` times a cycle at the middles of equal intervals (never
// exactly at a turning point, where the box velocity is ambiguous), over `cycles` whole cycles.
inline std::vector<double> cycle_means(Simulation& sim, long cycles, int per_cycle,
                                       const std::function<double(const EnergySample&)>& f) {
  std::vector<double> out;
  const double start = std::ceil(sim.time());
  for (long c = 0; c < cycles; ++c) {
    double sum = 0;
    for (int k = 0; k < per_cycle; ++k) {
      sim.run_until(start + c + (k + 0.5) / per_cycle);
      sum += f(sim.energies());
    }
    out.push_back(sum / per_cycle);
  }
  return out;
}

}  // namespace shaker::stress
