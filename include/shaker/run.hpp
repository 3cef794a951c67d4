#pragma once
// A run: the schedule (equilibrate, then average over whole cycles) around a Simulation, the
// samplers that feed the statistics, and the frame sinks. Writes the run's folder at the end,
// also when the run fails or is interrupted, so nothing measured is lost.
#include <atomic>
#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "shaker/scene.hpp"
#include "shaker/statistics.hpp"

namespace shaker {

struct Progress {
  double cycle = 0, cycles_planned = 0;  // planned: 0 when not known yet
  const char* phase = "";
  double collisions_per_second = 0;
  double energy = 0;                      // E* of the last sample
  double wall_seconds = 0;
};

struct RunHooks {
  std::function<void(const Progress&)> progress;  // called about twice a second
  // Called at the end of every cycle with its per-cycle means (in the order of cycle_value_names())
  // and the run's wall time so far: for measuring error against time (bench/accuracy).
  std::function<void(const std::vector<double>& cycle, double wall_seconds)> cycle_done;
  std::vector<FrameSink*> extra_sinks;            // get the picture frames (render.frames_every)
  bool skip_render_plugin = false;                // picture frames only to extra_sinks (tests)
  const std::atomic<bool>* stop = nullptr;        // set (e.g. by SIGINT) to end the run early
  double stop_after_cycles = -1;                  // stop as if interrupted after this many cycles in all
                                                  // (fractions stop mid-cycle; -1: never)
};

// One histogram per axis (velocity, or angular velocity for rough spheres), time-weighted: each
// value is counted with the time it was held (sphere-cycles), and so are its moments.
struct Histogram {
  double lo = 0, hi = 0;
  std::vector<std::vector<double>> counts;  // [axis][bin], sphere-cycles
  double sum[3] = {0, 0, 0}, sum2[3] = {0, 0, 0}, sum4[3] = {0, 0, 0};
  double outside[3] = {0, 0, 0};
  double weight = 0;                        // sphere-cycles in all
};

// Where a run's wall time went, seconds (since it last started, when resumed). The parts on the
// engine's thread add up to the wall time, `other` being what no part covers; rendering and
// encoding run on the picture thread, beside them, and picture_wait is what the engine's thread
// spent handing frames over and waiting for that thread (a full queue, the last frames at the end).
struct RunTiming {
  double event_loop = 0;       // the engine, the time-weighted histograms and profiles it feeds included
  double cycle_table = 0;      // per-cycle rows and the schedule's decisions on them
  double samples = 0;          // measuring the state at each instant, handing it to the writer thread
  double histograms = 0;       // the histograms' and profiles' snapshots and restarts
  double checkpoints = 0;
  double picture_wait = 0;
  double energy_chart = 0;     // energy_fractions.png, at the end
  double end_of_run = 0;       // steady-state statistics, summary.json, cycles.csv and the other files
  double other = 0;
  double rendering = 0;        // drawing frames and reading their pixels back (picture thread)
  double encoding = 0;         // the last PNGs and movie.mp4 (picture thread)
  double writing = 0;          // timeseries.csv and run.h5's observables (writer thread)
};

enum class RunStatus { Ok, NotSteady, Interrupted, Failed };
const char* name_of(RunStatus status);  // "ok", "not steady", "interrupted", "failed"

struct RunResult {
  Scene scene;
  RunStatus status = RunStatus::Ok;
  std::string failure;              // why, when status is Failed
  // "ok", "not steady", "interrupted" or "failed: <why>", as summary.json writes it; and back
  // (an unknown status throws std::invalid_argument).
  std::string status_text() const;
  void set_status_text(std::string_view text);
  void fail(const std::string& why);  // the first failure stands
  bool steady = false;
  std::string steady_note;
  long cycles_total = 0, equilibration_cycles = 0, averaging_cycles = 0;
  double equilibration_time = -1;   // cycles; -1: not determined
  long equilibration_window = 0;    // of the running mean it was found with (its resolution);
                                    // 0 with a time of -1: the x-energy fraction is too noisy
  int averaging_restarts = 0;       // times MSER moved the start of averaging later
  std::map<std::string, Estimate> means;  // steady-state means over per-cycle means
  CollisionCounts counts;           // whole run
  CollisionCounts counts_averaging; // averaging period only
  double wall_seconds = 0;
  double collisions_per_second = 0;  // over the wall time
  double engine_seconds = 0;         // of the wall time, in the event loop (0: not known)
  RunTiming timing;
  double engine_collisions_per_second() const { return engine_seconds > 0 ? counts.collisions() / engine_seconds : 0.0; }
  long distributions_from_cycle = -1;  // the histograms' and profiles' first cycle (-1: none)
  Histogram velocity_lab, velocity_box;
  Histogram angular_velocity;       // rough scenes only
  std::vector<std::vector<double>> profiles;  // [bin][density, Exx, Eyy, Ezz]
  // A mixture's, in the order of scene.species: each species' lab and box velocity histograms,
  // its x-profiles [species][bin][density, Exx, Eyy, Ezz] (energies per sphere of it, m v^2 / 2),
  // and for two species the segregation (docs/model.md): the index d_B - d_A over the blocks of
  // the averaging period with its error, each species' d_s and the profiles' overlap.
  std::vector<Histogram> species_velocity_lab, species_velocity_box;
  std::vector<std::vector<std::vector<double>>> species_profiles;
  bool segregation = false;
  Estimate segregation_index;
  double segregation_d_a = 0, segregation_d_b = 0, profile_overlap = 0;
  std::vector<std::map<std::string, double>> cycles;  // per-cycle means
  // A run with pictures draws energy_fractions.png; why it could not, when it could not.
  bool energy_chart = false;
  std::string energy_chart_error;
};

// An interrupted run (hooks.stop) writes checkpoint.h5 into its folder, as it does every
// output.checkpoint_every cycles; a run that finishes removes it.
RunResult run_scene(const Scene& scene, const RunHooks& hooks = {});
// Names of the per-cycle means (E, Gamma, ...), as in cycles.csv.
const std::vector<std::string>& cycle_value_names();
// Continues the run whose folder holds checkpoint.h5, bit for bit as if never stopped.
// Throws CheckpointError for a missing, damaged or foreign checkpoint.
RunResult resume_run(const std::filesystem::path& run_dir, const RunHooks& hooks = {});

}  // namespace shaker
