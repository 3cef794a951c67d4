// `shaker view SCENE`: a live window of the shaking box. The system is a shell Session, so the
// window's keys go through the same checked `set` as the shell's; the window itself is the
// render plugin's (render/plugin/live_view.cpp), loaded only here.
#include <cmath>
#include <cstdlib>
#include <iostream>

#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include "shaker/live_view.hpp"
#include "shell/shell.hpp"
#include "shell_command.hpp"
#ifdef SHAKER_HAVE_RENDER_LOADER
#include "render_loader.hpp"
#endif

namespace shaker {
namespace {

struct ViewCommandOptions {
  std::string scene;
  std::vector<std::string> sets;
  LiveViewOptions view;
  bool no_chart = false;
};

ViewCommandOptions& options() {
  static ViewCommandOptions o;
  return o;
}

class SessionSource final : public LiveSource {
 public:
  SessionSource(const std::string& scene, const std::vector<std::string>& sets) : scene_(scene), sets_(sets) {
    load();
  }

  RunInfo info() const override {
    const auto& config = session_.simulation().config();
    return run_info(config, session_.scene().name, {});  // a mixture's radii and masses too
  }

  Frame advance(double cycles) override {
    if (cycles > 0) session_.run_cycles(cycles);
    session_.simulation().positions(position_);
    session_.simulation().velocities(velocity_);
    session_.simulation().spins(spin_);
    EnergySample energy = session_.energies();
    energy.time = session_.time();
    return Frame{frames_++, session_.time(), static_cast<long>(std::floor(session_.time() + 1e-9)), energy,
                 position_, velocity_, spin_};
  }

  double change_amplitude(double factor) override {
    const Scene& scene = session_.scene();
    // The key holds lambda in the scene's unit (sigma or box sides); the engine's is in sigma.
    double lambda = scene.lambda * factor;
    if (scene.lambda == 0 && factor > 1) lambda = initial_lambda_ > 0 ? initial_lambda_ : 0.25;
    if (lambda < 1e-3 * (initial_lambda_ > 0 ? initial_lambda_ : 1.0)) lambda = 0;
    try {
      if (session_.simulation().config().law == ShakerLaw::None && lambda > 0) session_.set("shaker.law", "sawtooth");
      const std::string said = session_.set("shaker.lambda", fmt::format("{:.6g}", lambda));
      std::cout << fmt::format("t = {:.4g}: {}\n", session_.time(), said) << std::flush;
    } catch (const std::exception& e) {
      std::cout << "cannot change the amplitude: " << e.what() << "\n" << std::flush;
    }
    return session_.simulation().config().lambda;
  }

  const Scene& scene() const { return session_.scene(); }

  void reset() override {
    load();
    std::cout << "reset to the initial state\n" << std::flush;
  }

 private:
  void load() {
    if (scene_.empty()) session_.load_text("", "defaults", sets_);
    else session_.load_file(scene_, sets_);
    initial_lambda_ = session_.scene().lambda;
  }

  std::string scene_;
  std::vector<std::string> sets_;
  Session session_;
  double initial_lambda_ = 0;
  long frames_ = 0;
  std::vector<Vec3> position_, velocity_, spin_;
};

}  // namespace

CLI::App* add_view_command(CLI::App& app) {
  auto& o = options();
  CLI::App* cmd = app.add_subcommand("view", "a live window of the shaking box (needs a display)");
  cmd->add_option("scene", o.scene, "scene file (default: every key at its default)");
  cmd->add_option("--set", o.sets, "override a scene key, e.g. --set system.N=200 (repeatable)");
  cmd->add_option("--speed", o.view.cycles_per_second, "simulated cycles per second")->check(CLI::Range(1e-4, 1e4));
  cmd->add_option("--fps", o.view.frames_per_second, "frames drawn per second")->check(CLI::Range(1.0, 120.0));
  cmd->add_option("--width", o.view.width, "window width in pixels")->check(CLI::Range(200, 8192));
  cmd->add_option("--height", o.view.height, "window height in pixels")->check(CLI::Range(150, 8192));
  cmd->add_flag("--no-chart", o.no_chart, "no energy-fraction chart beside the box");
  cmd->add_option("--screenshot", o.view.screenshot_stem, "key s writes STEM_000.png, STEM_001.png, ...");
  cmd->add_option("--quit-after", o.view.quit_after_seconds, "close the window after this many seconds")
      ->check(CLI::Range(0.0, 1e6));
  cmd->footer("Keys: space pause/resume, + and - amplitude x1.25 and /1.25, r reset, s screenshot, q quit;\n"
              "the mouse rotates (left), pans (middle) and zooms (right, wheel).");
  return cmd;
}

int run_view_command([[maybe_unused]] const std::atomic<bool>& stop) {
  [[maybe_unused]] auto& o = options();  // unused without the render loader
  // Before anything loads VTK: without a display say so, never let a window abort the process.
  const char* display = std::getenv("DISPLAY");
  if (!display || !*display)
    throw std::runtime_error("view needs a display, and DISPLAY is not set (without one, use `shaker shell` "
                             "and its snapshot and plot commands)");
#ifdef SHAKER_HAVE_RENDER_LOADER
  SessionSource source(o.scene, o.sets);
  LiveViewOptions view = o.view;
  view.colormap = source.scene().render.colormap;  // the scene's render.* keys colour the spheres
  view.energy_frame = source.scene().render.energy_frame;
  view.chart = !o.no_chart;
  view.stop = &stop;
  std::string error;
  if (!run_live_view(source, view, error)) throw std::runtime_error("view: " + error);
  return stop ? 130 : 0;
#else
  throw std::runtime_error("view: this shaker was built without the render plugin");
#endif
}

}  // namespace shaker
