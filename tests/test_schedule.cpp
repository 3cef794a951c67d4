// The run's schedule alone, on hand-made per-cycle tables: when averaging begins, when it ends,
// when MSER starts it afresh, and what a run that never settles is told.
#include <catch2/catch.hpp>

#include <cmath>
#include <functional>
#include <random>

#include "run/schedule.hpp"

using namespace shaker;

namespace {

// Feeds cycles of E*(k), x_fraction(k), Gamma(k) (and Z_virial(k), if given) to next_step until the schedule is done
// (or `limit` cycles), counting `pairs` sphere-sphere collisions a cycle; returns the last step
// and every cycle at which averaging (re)began.
struct Played {
  ScheduleStep last;
  std::vector<long> begins;
  long cycles = 0;
};

Played play(const ScheduleSpec& spec, const std::function<double(long)>& E, std::uint64_t pairs = 1000,
            long limit = 100000, std::uint64_t seed = 1, const std::function<double(long)>& Z = nullptr) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> noise(0.0, 1.0);
  CycleTable table;
  Played p;
  p.last = next_step(spec, table, ScheduleState{});
  CollisionCounts counts;
  const std::size_t n_cols = CycleTable::names().size();
  for (long k = 0; k < limit && p.last.state.phase != RunPhase::Done; ++k) {
    std::vector<double> row(n_cols, 0.0);
    row[CycleTable::column_of("E")] = E(k) + 0.01 * noise(rng);
    row[CycleTable::column_of("x_fraction")] = 0.4 + 0.01 * noise(rng);
    row[CycleTable::column_of("Gamma")] = 0.9 + 0.01 * noise(rng);
    if (Z) row[CycleTable::column_of("Z_virial")] = Z(k) + 0.35 * noise(rng);
    counts.pair += pairs;
    table.append(std::move(row), counts);
    p.last = next_step(spec, table, p.last.state);
    if (p.last.begin_averaging) p.begins.push_back(p.last.state.averaging_start);
    p.cycles = static_cast<long>(table.size());
  }
  return p;
}

const auto flat = [](long) { return 1.0; };

}  // namespace

TEST_CASE("schedule: a fixed warm-up and a fixed number of averaged cycles", "[schedule]") {
  ScheduleSpec spec;
  spec.equilibration_cycles = 10;
  spec.averaging_cycles = 30;
  spec.n = 100;
  const Played p = play(spec, flat);
  REQUIRE(p.begins == std::vector<long>{10});
  CHECK(p.cycles == 40);
  CHECK(p.last.state.phase == RunPhase::Done);
  CHECK(p.last.state.restarts == 0);
  CHECK(p.last.state.note.empty());
}

TEST_CASE("schedule: equilibration = 0 averages from the first cycle", "[schedule]") {
  ScheduleSpec spec;
  spec.equilibration_cycles = 0;
  spec.averaging_cycles = 5;
  spec.n = 10;
  const ScheduleStep first = next_step(spec, CycleTable{}, ScheduleState{});
  CHECK(first.begin_averaging);
  CHECK(first.state.averaging_start == 0);
  CHECK(play(spec, flat).cycles == 5);
}

TEST_CASE("schedule: automatic warm-up starts averaging on a multiple of the window once flat", "[schedule]") {
  ScheduleSpec spec;
  spec.window = 20;
  spec.averaging_cycles = 200;
  spec.n = 100;
  // E* relaxes from 3 to 1 over a few tens of cycles: the window test waits for it.
  const Played p = play(spec, [](long k) { return 1.0 + 2.0 * std::exp(-k / 10.0); });
  REQUIRE(!p.begins.empty());
  CHECK(p.begins.front() % 20 == 0);
  CHECK(p.begins.front() >= 60);  // 2 exp(-40/10) = 0.04, still 4 sigma of a 20-cycle mean above 1
  CHECK(p.last.state.phase == RunPhase::Done);
}

TEST_CASE("schedule: a slow rise the window test misses makes MSER average afresh", "[schedule]") {
  ScheduleSpec spec;
  spec.window = 20;
  spec.averaging_cycles = 400;
  spec.n = 100;
  // A slow, small linear rise over 300 cycles, below the window test's 3 sigma over 20 cycles
  // but plain in the whole record: averaging must restart later than it first began.
  const Played p = play(spec, [](long k) { return k < 300 ? 0.9 + 0.1 * k / 300.0 : 1.0; });
  REQUIRE(p.begins.size() >= 2);
  CHECK(p.begins.back() > p.begins.front());
  CHECK(p.last.state.restarts == static_cast<int>(p.begins.size()) - 1);
  CHECK(p.cycles - p.begins.back() >= 400);  // a full averaging period after the last restart
}

TEST_CASE("schedule: a dense state's structure still settling in the virial pressure delays averaging",
          "[schedule]") {
  ScheduleSpec spec;
  spec.window = 20;
  spec.averaging_cycles = 200;
  spec.n = 100;
  // Table 1's run 10, in outline: E* and the x fraction look steady at once (the warm-up used to
  // end at cycle 40 on them alone), the virial pressure (per-cycle spread 0.35) relaxes by 3
  // over 40 cycles. Watched as well, its 20-cycle windows pass near cycle 80, 1 cycle's
  // spread above the steady value, and the first averaged cycles against the second half's
  // move the start on from there (ten seeds: 90-120).
  const auto settling = [](long k) { return 15.0 + 3.0 * std::exp(-k / 40.0); };
  const Played p = play(spec, flat, 1000, 100000, 1, settling);
  REQUIRE(!p.begins.empty());
  CHECK(p.begins.back() >= 80);
  CHECK(p.cycles - p.begins.back() >= 200);
  CHECK(p.last.state.restarts == static_cast<int>(p.begins.size()) - 1);
}

TEST_CASE("schedule: a steady series seldom averages afresh", "[schedule]") {
  ScheduleSpec spec;
  spec.window = 20;
  spec.averaging_cycles = 200;
  spec.n = 100;
  // The comparisons of the first 20 and 40 averaged cycles with the second half (three
  // columns, 2.5 sigma each) move a steady run on by 20 cycles: 8 of these 200 white-noise
  // runs; 20 would be 5 standard deviations of a 4% rate.
  int moved = 0;
  for (std::uint64_t seed = 1; seed <= 200; ++seed)
    moved += play(spec, flat, 1000, 100000, seed, [](long) { return 15.0; }).last.state.restarts > 0;
  CHECK(moved <= 20);
}

TEST_CASE("schedule: collisions per sphere, then on until the errors are resolved", "[schedule]") {
  ScheduleSpec spec;
  spec.equilibration_cycles = 0;
  spec.collisions_per_sphere = 100;
  spec.min_averaging_cycles = 50;
  spec.window = 20;
  spec.n = 100;
  // 1000 pairs a cycle = 20 collisions per sphere a cycle: 5 cycles would reach the target; the
  // minimum, the window multiple and resolved errors make it at least 60 (50 rounded up to 20s).
  const Played p = play(spec, flat);
  CHECK(p.cycles >= 60);
  CHECK(p.cycles % 20 == 0);
  CHECK(p.last.state.note.empty());
}

TEST_CASE("schedule: a transient (until_resolved = false) stops at its collision count", "[schedule]") {
  ScheduleSpec spec;
  spec.equilibration_cycles = 0;
  spec.collisions_per_sphere = 100;
  spec.min_averaging_cycles = 0;
  spec.until_resolved = false;
  spec.max_cycles = 300;
  spec.window = 20;
  spec.n = 100;
  // An elastic gas heating up: E grows every cycle, so its error is never resolved; with
  // until_resolved it would run to max_cycles, without it it stops at 5 cycles = 100 per sphere.
  const Played p = play(spec, [](long k) { return 1.0 + 0.05 * k; });
  CHECK(p.cycles == 5);
  CHECK(p.last.state.note.empty());
  spec.until_resolved = true;
  CHECK(play(spec, [](long k) { return 1.0 + 0.05 * k; }).cycles == 300);
}

TEST_CASE("schedule: a run that keeps drifting stops at max_cycles with no mean and says so", "[schedule]") {
  ScheduleSpec spec;
  spec.window = 20;
  spec.averaging_cycles = 100;
  spec.max_cycles = 300;
  spec.n = 100;
  const Played p = play(spec, [](long k) { return 1.0 + 0.01 * k; });
  CHECK(p.begins.empty());
  CHECK(p.cycles == 300);
  CHECK(p.last.state.never_steady);
  CHECK(p.last.state.note.find("schedule.max_cycles") != std::string::npos);
}

TEST_CASE("schedule: an unreachable collision target ends at max_cycles with a note", "[schedule]") {
  ScheduleSpec spec;
  spec.equilibration_cycles = 0;
  spec.collisions_per_sphere = 1e6;
  spec.max_cycles = 200;
  spec.window = 20;
  spec.n = 100;
  const Played p = play(spec, flat);
  CHECK(p.cycles == 200);
  CHECK(p.last.state.phase == RunPhase::Done);
  CHECK(p.last.state.note.find("max_cycles = 200") != std::string::npos);
}
