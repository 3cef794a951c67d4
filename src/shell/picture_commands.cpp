// snapshot and plot: pictures of the current instant and of the energies so far against time, both
// headless through the VTK render plugin (which is loaded only when one is asked for).
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <ostream>
#include <unistd.h>

#include <fmt/format.h>

#include "commands.hpp"
#include "pictures/charts.hpp"
#include "pictures/render_sinks.hpp"

namespace shaker::shell {
namespace {

void require_png(const std::string& path) {
  if (std::filesystem::path(path).extension() != ".png") throw ShellError(fmt::format("'{}' is not a .png file name", path));
}

void snapshot(Context& c, const Words& w) {
  expect_arguments("snapshot", w, 1, 1);
  require_png(w[0]);
  const Session& s = c.session;
  const std::filesystem::path target(w[0]);
  // The sink names its frames itself: draw into a folder of our own, then move the one frame.
  const std::filesystem::path folder =
      (target.has_parent_path() ? target.parent_path() : std::filesystem::path(".")) /
      fmt::format(".shaker-snapshot-{}", ::getpid());
  RenderOptions options = s.scene().render;
  options.chart = false;  // the chart is `plot`'s: one frame has no history to draw
  options.png = true;
  options.vtp = false;
  options.movie = false;
  options.frames_dir = folder;
  std::string error;
  std::unique_ptr<FrameSink> sink = make_render_sink(options, error);
  if (!sink) throw ShellError("snapshot: " + error);

  const auto& config = s.simulation().config();
  const RunInfo info = run_info(config, s.scene().name, folder);  // a mixture's radii and masses too
  std::vector<Vec3> position, velocity, spin;
  s.simulation().positions(position);
  s.simulation().velocities(velocity);
  s.simulation().spins(spin);
  EnergySample energy = s.energies();
  energy.time = s.time();
  Frame frame{0, s.time(), static_cast<long>(std::floor(s.time() + 1e-9)), energy, position, velocity, spin};
  try {
    sink->begin(info);
    sink->write(frame);
    sink->end();
    sink.reset();
    std::filesystem::rename(folder / "frame_00000.png", target);
  } catch (const std::exception& e) {
    std::error_code ignored;
    std::filesystem::remove_all(folder, ignored);
    throw ShellError(fmt::format("snapshot: cannot write '{}': {}", w[0], e.what()));
  }
  std::error_code ignored;
  std::filesystem::remove_all(folder, ignored);
  c.out << fmt::format("snapshot {} ({}x{}) at t = {:.6g}\n", w[0], options.width, options.height, s.time());
}

void plot(Context& c, const Words& w) {
  expect_arguments("plot", w, 1, 2);
  const std::string what = w.size() == 2 ? w[0] : "energy";
  const std::string& png = w.back();
  require_png(png);
  const Session& s = c.session;
  const ChartSpec chart = time_chart(s, what);
  std::string error;
  if (!draw_chart(chart, png, s.scene().render.gl, error)) throw ShellError("plot: " + error);
  const auto& samples = s.samples();
  const std::size_t marks = s.live_changes().size();
  c.out << fmt::format("plot {}: {} of {} samples, t = {:.6g} to {:.6g}{}\n", png, chart.title.substr(chart.title.find(": ") + 2),
                       samples.size(), samples.front().time, samples.back().time,
                       marks ? fmt::format(", {} live change{} marked", marks, marks == 1 ? "" : "s") : "");
}

}  // namespace

ChartSpec time_chart(const Session& s, const std::string& what) {
  if (what != "energy" && what != "E" && what != "Gamma")
    throw ShellError(fmt::format("plot: '{}' is not a chart (energy, E or Gamma)", what));
  const auto& samples = s.samples();
  if (samples.size() < 2) throw ShellError("plot: nothing sampled yet (run first)");
  const bool rough = s.simulation().config().rough;
  ChartSpec chart;
  chart.x_title = "time (cycles)";
  auto curve = [&](const std::string& label, auto value) {
    Series series;
    series.label = label;
    for (const EnergySample& e : samples) {
      const double v = value(e);
      if (!std::isfinite(v)) continue;  // a system at rest has no fractions
      series.x.push_back(e.time);
      series.y.push_back(v);
    }
    chart.series.push_back(std::move(series));
  };
  double reference = 0;  // a horizontal line: equipartition
  if (what == "energy") {
    chart.title = fmt::format("{}: energy fractions", s.scene().name);
    chart.y_title = "E_i / E";
    const char* labels[4] = {"E_xx / E", "E_yy / E", "E_zz / E", "E_rot / E"};
    for (int i = 0; i < (rough ? 4 : 3); ++i)
      curve(labels[i], [i](const EnergySample& e) { return (i < 3 ? e.lab[i] : e.rot.sum()) / e.total(); });
    reference = 1.0 / 3;
  } else if (what == "E") {
    chart.title = fmt::format("{}: energy per sphere", s.scene().name);
    chart.y_title = "E* = E / (m σ² ω²)";
    curve("E*", [](const EnergySample& e) { return e.total(); });
  } else {
    chart.title = fmt::format("{}: equipartition ratio", s.scene().name);
    chart.y_title = "Γ = 3 (E_yy + E_zz) / (2 E_tr)";
    curve("Γ", [](const EnergySample& e) { return e.gamma(); });
    reference = 1;
  }
  double lo = INFINITY, hi = -INFINITY;
  for (const Series& series : chart.series)
    for (double y : series.y) lo = std::min(lo, y), hi = std::max(hi, y);
  if (reference > 0) {
    chart.series.push_back({reference == 1 ? "1 (equipartition)" : "1/3", {samples.front().time, samples.back().time},
                            {reference, reference}, {}, true});
    lo = std::min(lo, reference), hi = std::max(hi, reference);
  }
  if (!(hi > lo)) lo -= 0.5, hi += 0.5;
  // A vertical mark at each live change, across the range the curves take.
  for (const LiveChange& change : s.live_changes())
    chart.series.push_back({fmt::format("set {} (t = {:.4g})", change.assignment, change.time),
                            {change.time, change.time}, {lo, hi}, {}, true});
  return chart;
}

void add_picture_commands(std::vector<Command>& table) {
  table.push_back({"snapshot", "snapshot FILE.png", "the current frame as a picture (headless)",
                   "Draws the box, its walls and the spheres coloured by kinetic energy at the current\n"
                   "instant, with time, E* and Gamma, through the VTK plugin (EGL: no display needed).\n"
                   "render.* keys (width, height, colormap, energy_frame, gl) choose how.",
                   snapshot});
  table.push_back({"plot", "plot [energy|E|Gamma] FILE.png", "chart of the energy fractions, E* or Gamma so far",
                   "At every sample since the system was built or restored: energy (the default) draws\n"
                   "E_xx/E, E_yy/E, E_zz/E (and E_rot/E for rough spheres) beside equipartition's 1/3;\n"
                   "E draws E*, the energy per sphere; Gamma the equipartition ratio beside 1. A vertical\n"
                   "line marks each key set live (`set`), where the running means restarted.",
                   plot});
}

}  // namespace shaker::shell
