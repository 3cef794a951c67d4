// A run: a scene's engine, the reporters that measure it and the sinks they write to, driven
// from one requested instant to the next until the schedule says it is done; then the steady
// state from the per-cycle table and the run's folder.
#include "shaker/run.hpp"

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>

#include <fmt/format.h>

#include "engine/initial_state.hpp"
#include "io/checkpoint.hpp"
#include "io/outputs.hpp"
#include "io/sample_thread.hpp"
#include "pictures/charts.hpp"
#include "pictures/colour_range.hpp"
#include "pictures/picture_thread.hpp"
#include "pictures/render_sinks.hpp"
#include "pictures/run_plot.hpp"
#include "run/driver.hpp"
#include "run/frame_reporter.hpp"
#include "run/run_checkpoint.hpp"
#include "run/sampler.hpp"
#include "run/steady_state.hpp"
#include "shaker/version.hpp"

namespace shaker {

const std::vector<std::string>& cycle_value_names() { return CycleTable::names(); }

namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point start) { return std::chrono::duration<double>(Clock::now() - start).count(); }

void prepare_out_dir(const Scene& s) {
  std::error_code ec;
  std::filesystem::create_directories(s.out_dir, ec);
  const auto probe = s.out_dir / ".write-test";
  std::ofstream f(probe);
  if (ec || !f)
    throw SceneError(s.source.string(), "output.dir",
                     fmt::format("cannot write to '{}'{}", s.out_dir.string(), ec ? ": " + ec.message() : ""));
  f.close();
  std::filesystem::remove(probe, ec);
}

// A reporter that calls `what` on a cadence.
class Every final : public Reporter {
 public:
  Every(Cadence cadence, std::function<void(const Instant&)> what) : cadence_(cadence), what_(std::move(what)) {}
  double next_time() const override { return cadence_.next(); }
  void report(const Instant& now) override {
    ++cadence_.done;
    what_(now);
  }
  const Cadence& cadence() const { return cadence_; }

 private:
  Cadence cadence_;
  std::function<void(const Instant&)> what_;
};

class Run {
 public:
  Run(const Scene& scene, const RunHooks& hooks, const CheckpointReader* resume);
  RunResult execute();

 private:
  void start_engine(const CheckpointReader* resume);
  void make_sinks(const CheckpointReader* resume);
  void make_reporters();
  void begin_averaging(const EnergySample& e);
  void after_cycle(const Instant& now);
  void checkpoint();
  void finish();
  void close_sinks();
  void collect_results();
  void draw_energy_chart();

  const Scene scene_;
  const RunHooks& hooks_;
  RunResult result_;
  const Clock::time_point start_ = Clock::now();
  RunParts parts_;  // the table, the schedule and the distributions live here; cadences in the reporters
  std::unique_ptr<Simulation> sim_;
  ScheduleSpec spec_;
  // Sinks.
  std::unique_ptr<TimeSeriesWriter> series_;
  std::unique_ptr<H5mdWriter> h5_;
  std::unique_ptr<SampleThread> sample_thread_;  // formats and writes the two above beside the engine
  std::unique_ptr<PictureThread> picture_sink_;
  std::unique_ptr<EnergyChartRecorder> chart_;
  std::vector<FrameSink*> trajectory_sinks_, picture_sinks_;
  // Reporters, in the order they see an instant.
  std::unique_ptr<FrameReporter> trajectory_, pictures_;
  std::unique_ptr<Sampler> sampler_;
  std::unique_ptr<Every> cycles_done_, checkpoints_, stop_;
  std::unique_ptr<Driver> driver_;
  bool stop_reached_ = false;
  Clock::time_point last_progress_ = start_;
  // Parts of the wall time not in a reporter's report() (see collect_timing()).
  double histogram_seconds_ = 0, closing_seconds_ = 0, picture_end_seconds_ = 0, drain_seconds_ = 0;
  double histograms_in_cycles_ = 0;  // of histogram_seconds_, inside after_cycle()
  double checkpoint_seconds_ = 0;  // in checkpoints not made by the reporter (interruptions)
  void collect_timing();
};

Run::Run(const Scene& scene, const RunHooks& hooks, const CheckpointReader* resume) : scene_(scene), hooks_(hooks) {
  prepare_out_dir(scene_);
  result_.scene = scene_;
  spec_ = ScheduleSpec::of(scene_);
  start_engine(resume);
  make_sinks(resume);
  make_reporters();
  if (resume) {
    if (parts_.distributions) parts_.distributions->attach(*sim_);
  } else {
    const ScheduleStep step = next_step(spec_, parts_.table, parts_.schedule);
    parts_.schedule = step.state;
    if (step.begin_averaging) begin_averaging(sim_->energies());
  }
}

// The engine, and what the run had measured: nothing yet, or a checkpoint's.
void Run::start_engine(const CheckpointReader* resume) {
  if (resume) {
    sim_ = restore_simulation(scene_.system_config(), *resume, "engine");
    load_run_parts(*resume, scene_, parts_);
    result_.averaging_restarts = parts_.schedule.restarts;
    return;
  }
  sim_ = make_simulation(scene_.system_config(), make_initial_state(scene_));
  parts_.table = CycleTable(*sim_, 0.0);
  parts_.trajectory = {scene_.trajectory_every, 0, 0};
  parts_.pictures = {scene_.frames_every, scene_.frames_until, 0};
  parts_.checkpoints = {scene_.checkpoint_every, 0, 1};
  // One colour range for the whole run, from its first frame (the initial state).
  const bool chosen = std::isfinite(scene_.render.energy_min) && std::isfinite(scene_.render.energy_max);
  if (scene_.frames_every > 0 && !hooks_.skip_render_plugin && !chosen) {
    std::vector<Vec3> v;
    sim_->velocities(v);
    // A mixture's spheres weigh their species' mass, as the renderer colours them.
    const RunInfo info = run_info(sim_->config(), scene_.name, scene_.out_dir);
    parts_.colour_top =
        first_frame_colour_top(v, scene_.render.energy_frame == "box" ? sim_->box().V(0.0) : 0.0, info.masses);
  }
}

// The time series, the H5MD trajectory (when asked), pictures (when asked), the caller's.
void Run::make_sinks(const CheckpointReader* resume) {
  const RunInfo info = run_info(sim_->config(), scene_.name, scene_.out_dir);
  series_ = resume ? std::make_unique<TimeSeriesWriter>(scene_, parts_.series_bytes) : std::make_unique<TimeSeriesWriter>(scene_);
  if (scene_.h5md) {
    h5_ = resume ? std::make_unique<H5mdWriter>(scene_, parts_.h5_samples, parts_.h5_frames)
                 : std::make_unique<H5mdWriter>(scene_, info);
    trajectory_sinks_.push_back(h5_.get());
  }
  picture_sinks_ = hooks_.extra_sinks;
  if (scene_.frames_every > 0 && !hooks_.skip_render_plugin) {
    Scene drawn = scene_;
    if (!std::isnan(parts_.colour_top)) {
      drawn.render.energy_min = 0.0;
      drawn.render.energy_max = parts_.colour_top;
      drawn.render.energy_range_note = kFirstFrameColourNote;
    }
    picture_sink_ = std::make_unique<PictureThread>([drawn] { return make_picture_sink(drawn); });
    picture_sinks_.push_back(picture_sink_.get());
    chart_ = std::make_unique<EnergyChartRecorder>(scene_.samples_per_cycle);
    if (resume) chart_->load(*resume, "run/energy_chart");
  }
  for (FrameSink* s : trajectory_sinks_) s->begin(info);
  for (FrameSink* s : picture_sinks_) s->begin(info);
}

// In the order they see an instant: frames, samples, the cycle's row, what is decided on it,
// checkpoints, and --stop-after (stop as if interrupted once this many cycles have run in all).
void Run::make_reporters() {
  trajectory_ = std::make_unique<FrameReporter>(parts_.trajectory, parts_.trajectory_frames);
  for (FrameSink* s : trajectory_sinks_) trajectory_->add(*s);
  pictures_ = std::make_unique<FrameReporter>(parts_.pictures, parts_.picture_frames);
  if (scene_.frames_every > 0)
    for (FrameSink* s : picture_sinks_) pictures_->add(*s);
  sampler_ = std::make_unique<Sampler>(scene_.samples_per_cycle, parts_.samples);
  std::vector<SampleSink*> written{series_.get()};
  if (h5_) written.push_back(h5_.get());
  sample_thread_ = std::make_unique<SampleThread>(written);
  sampler_->add(*sample_thread_);
  if (chart_ && scene_.timeseries) sampler_->add(*chart_);  // else from the per-cycle means, as cycles.csv holds them
  cycles_done_ = std::make_unique<Every>(Cadence{1.0, 0, static_cast<long>(parts_.table.size()) + 1},
                                         [this](const Instant& now) { after_cycle(now); });
  checkpoints_ = std::make_unique<Every>(parts_.checkpoints, [this](const Instant&) { checkpoint(); });
  stop_ = std::make_unique<Every>(Cadence{hooks_.stop_after_cycles >= 0 ? hooks_.stop_after_cycles : 0.0, 0, 1},
                                  [this](const Instant&) { stop_reached_ = true; });
  driver_ = std::make_unique<Driver>(*sim_);
  driver_->engine_seconds = parts_.engine_seconds_before;
  for (Reporter* r : std::initializer_list<Reporter*>{trajectory_.get(), pictures_.get(), sampler_.get(), &parts_.table,
                                                       cycles_done_.get(), checkpoints_.get(), stop_.get()})
    driver_->add(*r);
}

// The time-weighted distributions go with the averaging period: the engine hands them every
// flight from its start on; when MSER moves that start later, they drop what came before.
void Run::begin_averaging(const EnergySample& e) {
  struct Tally {  // on every way out
    double& seconds;
    Clock::time_point start;
    ~Tally() { seconds += seconds_since(start); }
  } tally{histogram_seconds_, Clock::now()};
  const long start = parts_.schedule.averaging_start;
  if (parts_.distributions) {
    parts_.distributions->restart_from(*sim_, start, static_cast<long>(parts_.table.size()));
    return;
  }
  if (!scene_.histograms && !scene_.profiles) return;
  parts_.distributions = std::make_unique<Distributions>(scene_, e, sim_->box().wall_speed(), start);
  parts_.distributions->attach(*sim_);
  sim_->restart_flights();
}

// A whole cycle is in the table: the caller's hook, the schedule, progress.
void Run::after_cycle(const Instant& now) {
  const double wall = parts_.wall_seconds_before + std::chrono::duration<double>(Clock::now() - start_).count();
  if (hooks_.cycle_done) hooks_.cycle_done(parts_.table.row(parts_.table.size() - 1), wall);
  const double histograms_before = histogram_seconds_;
  const auto mark = Clock::now();
  if (parts_.distributions) parts_.distributions->cycle_done(*sim_, static_cast<long>(parts_.table.size()));
  histogram_seconds_ += seconds_since(mark);
  const ScheduleStep step = next_step(spec_, parts_.table, parts_.schedule);
  parts_.schedule = step.state;
  if (step.begin_averaging) {
    begin_averaging(now.energies);
    result_.averaging_restarts = parts_.schedule.restarts;
  }
  histograms_in_cycles_ += histogram_seconds_ - histograms_before;
  const auto clock_now = Clock::now();
  if (hooks_.progress && clock_now - last_progress_ > std::chrono::milliseconds(500)) {
    last_progress_ = clock_now;
    const double secs = parts_.wall_seconds_before + std::chrono::duration<double>(clock_now - start_).count();
    const ScheduleState& st = parts_.schedule;
    Progress p;
    p.cycle = static_cast<double>(parts_.table.size());
    p.phase = st.phase == RunPhase::Equilibrating ? "equilibrating" : "averaging";
    if (st.phase == RunPhase::Averaging && scene_.averaging_cycles > 0) p.cycles_planned = st.averaging_start + scene_.averaging_cycles;
    else if (spec_.equilibration_cycles >= 0 && st.phase == RunPhase::Equilibrating && scene_.averaging_cycles > 0)
      p.cycles_planned = scene_.equilibration_cycles + scene_.averaging_cycles;
    p.collisions_per_second = now.sim.counts().collisions() / secs;
    p.energy = now.energies.total();
    p.wall_seconds = secs;
    hooks_.progress(p);
  }
}

// The engine and everything measured, with the output files flushed to match.
void Run::checkpoint() {
  sample_thread_->drain();
  parts_.series_bytes = series_->flush();
  if (h5_) {
    h5_->flush();
    parts_.h5_samples = h5_->samples();
    parts_.h5_frames = h5_->frames();
  }
  parts_.samples = sampler_->taken();
  parts_.trajectory = trajectory_->cadence();
  parts_.trajectory_frames = trajectory_->emitted();
  parts_.pictures = pictures_->cadence();
  parts_.picture_frames = pictures_->emitted();
  parts_.checkpoints = checkpoints_->cadence();
  const double wall = parts_.wall_seconds_before;
  parts_.wall_seconds_before += std::chrono::duration<double>(Clock::now() - start_).count();
  parts_.engine_seconds_before = driver_->engine_seconds;
  CheckpointWriter out(scene_.out_dir / "checkpoint.h5");
  out.put_text("version", version);
  save_scene(out, scene_);
  sim_->save(out, "engine");
  save_run_parts(out, parts_);
  if (chart_) chart_->save(out, "run/energy_chart");
  out.commit();
  parts_.wall_seconds_before = wall;
}

RunResult Run::execute() {
  try {
    while (parts_.schedule.phase != RunPhase::Done) {
      if ((hooks_.stop && hooks_.stop->load()) || stop_reached_) {
        const auto mark = Clock::now();
        checkpoint();
        checkpoint_seconds_ += seconds_since(mark);
        result_.status = RunStatus::Interrupted;
        break;
      }
      driver_->step();
    }
  } catch (const std::exception& err) {
    // A numerical failure, or a sink that cannot write: keep everything measured so far.
    result_.fail(err.what());
  }
  finish();
  return result_;
}

void Run::finish() {
  const ScheduleState& st = parts_.schedule;
  if (st.never_steady) result_.status = RunStatus::NotSteady;
  result_.steady_note = st.note;
  // The flights in progress close the distributions.
  auto mark = Clock::now();
  try {
    sim_->flush_flights();
  } catch (const std::exception& err) {
    if (result_.status == RunStatus::Ok) result_.fail(err.what());
  }
  histogram_seconds_ += seconds_since(mark);
  close_sinks();
  mark = Clock::now();
  collect_results();
  result_.timing.end_of_run = seconds_since(mark);
  if (chart_) {
    mark = Clock::now();
    draw_energy_chart();
    result_.timing.energy_chart = seconds_since(mark);
  }
  collect_timing();
  write_run_outputs(result_);  // throws (naming the file) when even this cannot be written
  if (st.phase == RunPhase::Done) {
    std::error_code ec;
    std::filesystem::remove(scene_.out_dir / "checkpoint.h5", ec);  // finished: nothing left to resume
  }
}

// The final state into the trajectory, then every sink closed. An output that cannot be written
// (a full disk) must not cost the others, nor the numbers: each is tried, and the first failure
// becomes the status (summary.json is written last).
void Run::close_sinks() {
  std::vector<std::string> write_errors;
  auto attempt = [&](const std::function<void()>& write) {
    try {
      write();
    } catch (const std::exception& err) {
      write_errors.push_back(err.what());
    }
  };
  auto mark = Clock::now();
  attempt([&] { sample_thread_->drain(); });
  drain_seconds_ = seconds_since(mark);
  attempt([&] {
    if (h5_) trajectory_->emit(Instant{*sim_, sim_->time(), sim_->energies()});
  });
  for (FrameSink* s : trajectory_sinks_) attempt([&] { s->end(); });
  mark = Clock::now();
  for (FrameSink* s : picture_sinks_) attempt([&] { s->end(); });
  picture_end_seconds_ = seconds_since(mark);
  mark = Clock::now();
  attempt([&] { series_->close(); });
  closing_seconds_ = seconds_since(mark);
  if (!write_errors.empty()) result_.fail(write_errors.front());
}

// Counts, times, the per-cycle table, and the steady state with its honesty checks.
void Run::collect_results() {
  const ScheduleState& st = parts_.schedule;
  const CycleTable& table = parts_.table;
  result_.counts = sim_->counts();
  result_.engine_seconds = driver_->engine_seconds;
  result_.cycles_total = static_cast<long>(table.size());
  result_.equilibration_cycles = st.averaging_began ? st.averaging_start : result_.cycles_total;
  if (st.averaging_began) {
    result_.averaging_cycles = result_.cycles_total - st.averaging_start;
    result_.counts_averaging = result_.counts - table.counts_before(static_cast<std::size_t>(st.averaging_start));
  }
  for (const auto& row : table.rows()) {
    std::map<std::string, double> m;
    for (std::size_t c = 0; c < row.size(); ++c) m[table.column_names()[c]] = row[c];
    result_.cycles.push_back(std::move(m));
  }
  const Distributions* d = parts_.distributions.get();
  if (d) result_.distributions_from_cycle = d->start();
  if (d && d->velocities()) {
    result_.velocity_lab = d->velocities()->lab();
    result_.velocity_box = d->velocities()->box();
    result_.angular_velocity = d->velocities()->spin();
  }
  if (result_.averaging_cycles < 2) return;
  SteadyState steady = steady_state(table, st.averaging_start, scene_);
  result_.means = std::move(steady.means);
  result_.steady = steady.steady;
  if (!steady.steady) {
    if (result_.status == RunStatus::Ok) result_.status = RunStatus::NotSteady;
    result_.steady_note = steady.note;
  }
  result_.equilibration_window = steady.equilibration_window;
  result_.equilibration_time = steady.equilibration_time;
  if (d && d->profiles()) result_.profiles = d->profiles()->profiles(scene_.n);
  if (d) d->species_results(scene_, result_);
}

// The wall time (all but writing the folder's files) and where it went.
void Run::collect_timing() {
  const double session = seconds_since(start_);
  result_.wall_seconds = parts_.wall_seconds_before + session;
  result_.collisions_per_second = result_.counts.collisions() / std::max(result_.wall_seconds, 1e-9);
  RunTiming& t = result_.timing;
  const Driver& d = *driver_;
  t.event_loop = d.engine_seconds - parts_.engine_seconds_before;
  t.cycle_table = d.report_seconds(parts_.table) + d.report_seconds(*cycles_done_) - histograms_in_cycles_;
  t.samples = d.measure_seconds + d.report_seconds(*sampler_) + d.report_seconds(*trajectory_) + drain_seconds_ +
              closing_seconds_;
  t.writing = sample_thread_->seconds();
  t.histograms = histogram_seconds_;
  t.checkpoints = d.report_seconds(*checkpoints_) + checkpoint_seconds_;
  t.picture_wait = d.report_seconds(*pictures_) + picture_end_seconds_;
  if (picture_sink_) {
    t.rendering = picture_sink_->drawing_seconds();
    t.encoding = picture_sink_->ending_seconds();
  } else if (!picture_sinks_.empty()) {
    t.rendering = d.report_seconds(*pictures_);  // the caller's sinks, on this thread
    t.picture_wait = 0;
  }
  t.other = session - (t.event_loop + t.cycle_table + t.samples + t.histograms + t.checkpoints + t.picture_wait +
                       t.energy_chart + t.end_of_run + d.report_seconds(*stop_));
}

// energy_fractions.png: the run's numbers stand whatever the chart does; summary.json notes it.
void Run::draw_energy_chart() {
  result_.energy_chart = true;
  const std::string title = fmt::format("{}: N = {}, rho = {}, lambda = {:.4g}, eps = {}", scene_.name, scene_.n,
                                        scene_.rho, scene_.amplitude(), scene_.restitution.eps);
  try {
    const auto panels = chart_->panels(title, parts_.table.rows());
    if (panels.empty()) result_.energy_chart_error = "fewer than two samples to draw";
    else draw_chart_grid(panels, 1, scene_.out_dir / "energy_fractions.png", scene_.render.gl, result_.energy_chart_error);
  } catch (const std::exception& err) {
    result_.energy_chart_error = err.what();
  }
}

}  // namespace

RunResult run_scene(const Scene& scene, const RunHooks& hooks) { return Run(scene, hooks, nullptr).execute(); }

RunResult resume_run(const std::filesystem::path& run_dir, const RunHooks& hooks) {
  const auto file = run_dir / "checkpoint.h5";
  const CheckpointReader in(file);
  if (const std::string v = in.get_text("version"); v != version)
    throw CheckpointError(fmt::format("{}: written by shaker {}; this is shaker {}, which cannot continue it bit for bit",
                                      file.string(), v, version));
  Scene scene = scene_of_checkpoint(in, file.string());
  scene.out_dir = run_dir;
  return Run(scene, hooks, &in).execute();
}

}  // namespace shaker
