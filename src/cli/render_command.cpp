#include "render_command.hpp"

#include <cmath>
#include <filesystem>
#include <iostream>

#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include "io/h5md_reader.hpp"
#include "pictures/render_sinks.hpp"
#include "pictures/run_plot.hpp"

namespace shaker {

namespace {

struct RenderCommandOptions {
  std::string run_dir;
  RenderOptions render;
  bool no_chart = false;
  long every = 1;
  std::string frames_dir;
};

RenderCommandOptions& options() {
  static RenderCommandOptions o;
  return o;
}

// One colour range for every frame drawn, taken before drawing: zero to the 99th percentile of
// the spheres' energies over all of them (energy_range_top), in the frame the colours show.
// Reading every frame first also finds a damaged one before any picture is made.
double colour_range_top(const H5mdReader& reader, const std::vector<std::size_t>& drawn, bool box_frame) {
  const StoredRunInfo& run = reader.run();
  // At most about 4 million energies: every stride-th sphere, offset frame by frame.
  constexpr std::size_t most = std::size_t{1} << 22;
  const std::size_t n = static_cast<std::size_t>(run.info.n);
  const std::size_t stride = std::max<std::size_t>(1, (n * drawn.size() + most - 1) / most);
  std::vector<float> energies;
  std::vector<Vec3> position, velocity, spin;
  for (std::size_t j = 0; j < drawn.size(); ++j) {
    const std::size_t k = drawn[j];
    reader.read_frame(k, position, velocity, spin);
    const Vec3 frame_velocity(box_frame ? run.frame_box_v[k] : 0.0, 0, 0);
    for (std::size_t i = j % stride; i < n; i += stride) {
      const double m = run.info.masses.empty() ? 1.0 : run.info.masses[i];
      energies.push_back(static_cast<float>(0.5 * m * (velocity[i] - frame_velocity).squaredNorm()));
    }
  }
  return energy_range_top(energies);
}

}  // namespace

CLI::App* add_render_command(CLI::App& app) {
  auto& o = options();
  CLI::App* cmd = app.add_subcommand("render", "draw the frames of a stored run (its run.h5) again, without simulating");
  cmd->footer("Energies (1/2 m v^2, lab or box frame) and the frames of stored arrays: docs/model.md");
  cmd->add_option("run_dir", o.run_dir,
                  "a run's output folder, e.g. out/demo (needs run.h5 with particle frames), or one H5MD file, "
                  "e.g. a state saved by `shaker shell`")
      ->required();
  cmd->add_option("--width", o.render.width, "frame width in pixels")->check(CLI::Range(16, 8192));
  cmd->add_option("--height", o.render.height, "frame height in pixels")->check(CLI::Range(16, 8192));
  cmd->add_option("--gl", o.render.gl, "OpenGL backend: egl (no X), x, osmesa")->check(CLI::IsMember({"egl", "x", "osmesa", "auto"}));
  cmd->add_option("--colormap", o.render.colormap, "viridis, inferno, coolwarm, jet, gray")
      ->check(CLI::IsMember({"viridis", "inferno", "coolwarm", "jet", "gray"}));
  cmd->add_option("--energy-frame", o.render.energy_frame, "kinetic energy for colours: lab or box")->check(CLI::IsMember({"lab", "box"}));
  cmd->add_option("--energy-min", o.render.energy_min, "lower end of the colour range (with --energy-max; default 0)");
  cmd->add_option("--energy-max", o.render.energy_max,
                  "upper end of the colour range (default: the 99th percentile of the sphere energies over every frame drawn)");
  cmd->add_flag("--no-chart", o.no_chart, "no energy-fraction chart beside the box");
  cmd->add_option("--every", o.every, "draw every K-th stored frame")->check(CLI::Range(1L, 1000000000L));
  cmd->add_flag("--movie", o.render.movie, "also encode movie.mp4 (ffmpeg) from the frames");
  cmd->add_option("--fps", o.render.fps, "movie frame rate")->check(CLI::Range(0.1, 240.0));
  cmd->add_flag("--vtp", o.render.vtp, "also write VTK XML frames (.vtp) and a .pvd for ParaView");
  cmd->add_option("--frames-dir", o.frames_dir,
                  "where the frames, frames.pvd, movie.mp4 and energy_fractions.png go (default RUN_DIR/frames, or "
                  "FILE's folder/STEM_frames); never the run's own folder unless asked");
  return cmd;
}

int run_render_command() {
  auto& o = options();
  // A run's folder, or a single H5MD file (a shell's saved state): frames go beside it.
  const std::filesystem::path given = o.run_dir;
  const bool single_file = std::filesystem::is_regular_file(given);
  if (!single_file && !std::filesystem::is_directory(given))
    throw std::runtime_error(fmt::format("render: '{}' is neither a run's folder nor an H5MD file", o.run_dir));
  const std::filesystem::path dir = single_file ? (given.has_parent_path() ? given.parent_path() : ".") : given;
  const auto h5 = single_file ? given : dir / "run.h5";
  if (!std::filesystem::exists(h5))
    throw std::runtime_error(fmt::format("render: '{}' holds no run.h5 (was the run made with output.h5md = false?)", o.run_dir));
  const H5mdReader reader(h5);
  const StoredRunInfo& run = reader.run();

  // Stored frames at distinct times (files written before run.h5 kept its times increasing can
  // repeat the last trajectory frame as the final state).
  std::vector<std::size_t> picks;
  double last_time = -INFINITY;
  for (std::size_t k = 0; k < run.frame_times.size(); ++k)
    if (run.frame_times[k] > last_time + 1e-12) {
      picks.push_back(k);
      last_time = run.frame_times[k];
    }
  std::vector<std::size_t> drawn;
  for (std::size_t i = 0; i < picks.size(); i += static_cast<std::size_t>(o.every)) drawn.push_back(picks[i]);
  if (drawn.empty()) throw std::runtime_error(fmt::format("render: '{}' holds no particle frames", h5.string()));

  RenderOptions render = o.render;
  const bool given_min = std::isfinite(render.energy_min), given_max = std::isfinite(render.energy_max);
  if (given_min && !given_max) throw std::runtime_error("render: --energy-min needs --energy-max");
  if (given_max && !given_min) render.energy_min = 0;
  if (given_max && !(render.energy_max > render.energy_min))
    throw std::runtime_error(fmt::format("render: --energy-max {} must exceed --energy-min {}", render.energy_max, render.energy_min));
  // Every frame is read before any is drawn: a damaged file stops here, having written nothing.
  const double top = colour_range_top(reader, drawn, render.energy_frame == "box");
  if (!given_max) {
    render.energy_min = 0;
    render.energy_max = top;
    render.energy_range_note = fmt::format("99th percentile\nof {} frame{}", drawn.size(), drawn.size() == 1 ? "" : "s");
  }
  // A chart of a single instant would be flat lines over an axis a thousandth of a cycle wide.
  const bool one_instant = drawn.size() == 1;
  render.chart = !o.no_chart && !one_instant;
  const auto default_frames = single_file ? dir / (given.stem().string() + "_frames") : dir / "frames";
  render.frames_dir = o.frames_dir.empty() ? default_frames : std::filesystem::path(o.frames_dir);
  // Files left by an earlier, longer rendering would join the movie or the collection: remove them.
  std::error_code ignored;
  if (std::filesystem::is_directory(render.frames_dir))
    for (const auto& entry : std::filesystem::directory_iterator(render.frames_dir, ignored)) {
      const std::string name = entry.path().filename().string();
      const std::string ext = entry.path().extension().string();
      const bool frame_file = (name.rfind("frame_", 0) == 0 || name.rfind("box_", 0) == 0) && (ext == ".png" || ext == ".vtp");
      if (frame_file || name == "frames.pvd") std::filesystem::remove(entry.path(), ignored);
    }
  std::string error;
  auto sink = make_render_sink(render, error);
  if (!sink) throw std::runtime_error("render: no pictures can be made: " + error);

  // Everything this command writes goes to the frames' folder, never into the run it reads.
  RunInfo info = run.info;
  info.out_dir = render.frames_dir;
  std::vector<Vec3> position, velocity, spin;
  sink->begin(info);
  long index = 0;
  for (std::size_t k : drawn) {
    reader.read_frame(k, position, velocity, spin);
    const EnergySample e = stored_frame_energies(run, k, velocity, spin);
    for (Vec3& p : position) p.x() += e.box_x;  // stored box-frame, frames want the lab frame
    const double t = e.time;
    const Frame frame{index++, t, static_cast<long>(std::floor(t + 1e-9)), e, position, velocity, spin};
    sink->write(frame);
  }
  sink->end();
  const auto& out = render.frames_dir;
  std::cout << fmt::format("render: {} frame{} of {}x{} from {} ({} stored) in {}{}\n", drawn.size(), drawn.size() == 1 ? "" : "s",
                           render.width, render.height, h5.string(), picks.size(), out.string(),
                           one_instant && !o.no_chart ? " (one instant: no energy chart)" : "");
  std::cout << fmt::format("render: colours {:.4g} to {:.4g} ({} kinetic energy) in every frame{}\n", render.energy_min,
                           render.energy_max, render.energy_frame,
                           given_max ? ", as given" : ", the 99th percentile of every frame drawn, rounded up");
  if (render.movie) std::cout << fmt::format("render: {}\n", (out / "movie.mp4").string());
  if (render.vtp) std::cout << fmt::format("render: {} (open it in ParaView)\n", (out / "frames.pvd").string());
  // The run's energy shares, when the folder holds a run (a lone state file has no cycles.csv).
  if (single_file && !std::filesystem::exists(dir / "cycles.csv")) return 0;
  if (write_energy_fractions_png(dir, out, run.info.scene_name + ": energy fractions", render.gl, error))
    std::cout << fmt::format("render: {}\n", (out / "energy_fractions.png").string());
  else
    std::cerr << fmt::format("shaker: warning: no energy_fractions.png: {}\n", error);
  return 0;
}

}  // namespace shaker
