#pragma once
// When a run averages and when it stops, decided from its per-cycle table alone, so that the
// schedule is tested without an engine: equilibrate for a set number of cycles or until E*, the
// x-energy fraction and the virial pressure stop drifting, average until the target (cycles,
// collisions per sphere or an error), and when the whole record then shows a longer warm-up
// than was discarded (MSER, or first averaged cycles unlike the second half), average afresh
// from there.
#include <string>

#include "run/cycle_table.hpp"
#include "shaker/scene.hpp"

namespace shaker {

enum class RunPhase { Equilibrating, Averaging, Done };

struct ScheduleSpec {
  double equilibration_cycles = -1;  // < 0: automatic
  double averaging_cycles = 0, collisions_per_sphere = 0, min_averaging_cycles = 50, target_error = 0;
  bool until_resolved = true;
  double max_cycles = 1e5, window = 20;
  long n = 0;  // spheres
  static ScheduleSpec of(const Scene& scene);
};

struct ScheduleState {
  RunPhase phase = RunPhase::Equilibrating;
  bool averaging_began = false;  // (phase Done does not tell)
  long averaging_start = 0;      // the first averaged cycle
  int restarts = 0;              // times MSER or the leading-cycles test moved the start later
  bool never_steady = false;     // still drifting at max_cycles: no mean
  std::string note;
};

// The state after the table's last cycle (or, with an empty table, at the start: averaging then
// begins at once only with schedule.equilibration = 0), and whether
// averaging (re)begins there at state.averaging_start: the caller then restarts what it
// accumulates over the averaging period.
struct ScheduleStep {
  ScheduleState state;
  bool begin_averaging = false;
};
ScheduleStep next_step(const ScheduleSpec& spec, const CycleTable& table, ScheduleState state);

}  // namespace shaker
