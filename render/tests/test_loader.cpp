// The engine's side: only shaker_render_loader is linked (no VTK). A run without pictures must
// load nothing; a run with pictures gets its sink through dlopen.
#include <catch2/catch.hpp>

#include <cstdlib>
#include <fstream>
#include <random>
#include <string>
#include <vector>

#include "render_loader.hpp"
#include "synthetic_frames.hpp"

using namespace shaker;
using namespace shaker::render_test;

namespace {

// True when a shared object whose path contains `name` is mapped into this process.
bool mapped(const std::string& name) {
  std::ifstream maps("/proc/self/maps");
  std::string line;
  while (std::getline(maps, line))
    if (line.find(name) != std::string::npos) return true;
  return false;
}

// A numeric sink, as the engine's writers are: it sees frames and draws nothing.
struct EnergyLog final : FrameSink {
  std::vector<double> energies;
  void write(const Frame& frame) override { energies.push_back(frame.energy.total()); }
};

// Width and height from a PNG's header (IHDR), without VTK.
std::pair<int, int> png_size(const std::filesystem::path& png) {
  std::ifstream in(png, std::ios::binary);
  unsigned char header[24] = {};
  in.read(reinterpret_cast<char*>(header), sizeof header);
  auto big_endian = [&](int at) { return header[at] << 24 | header[at + 1] << 16 | header[at + 2] << 8 | header[at + 3]; };
  return {big_endian(16), big_endian(20)};
}

void use_built_module() { setenv("SHAKER_RENDER_MODULE", SHAKER_RENDER_MODULE_PATH, 1); }

}  // namespace

TEST_CASE("a run without pictures loads no render module and no GL", "[loader]") {
  SyntheticRun synthetic(100, 6.0, 1.0);
  EnergyLog log;
  std::vector<FrameSink*> sinks = {&log};
  for (FrameSink* sink : sinks) sink->begin(synthetic.run);
  for (long i = 0; i < 100; ++i)
    for (FrameSink* sink : sinks) sink->write(synthetic.frame(i, i / 25.0));
  for (FrameSink* sink : sinks) sink->end();
  CHECK(log.energies.size() == 100);
  CHECK(render_modules_loaded() == 0);
  CHECK(render_sinks_created() == 0);
  CHECK(render_charts_drawn() == 0);
  CHECK_FALSE(mapped("libshaker_render"));
  CHECK_FALSE(mapped("libvtk"));
  CHECK_FALSE(mapped("libEGL"));
  CHECK_FALSE(mapped("libGL"));
}

TEST_CASE("a missing module is reported with the places looked at", "[loader]") {
  setenv("SHAKER_RENDER_MODULE", "/nonexistent/libshaker_render.so", 1);
  std::string error;
  CHECK_FALSE(load_render_sink(RenderOptions{}, error));
  CHECK(error.find("/nonexistent/libshaker_render.so: not there") != std::string::npos);
  CHECK(render_modules_loaded() == 0);
}

TEST_CASE("the loader opens the module and its sink renders frames", "[loader]") {
  use_built_module();
  const auto out = output_dir("loader");
  RenderOptions options;
  options.width = 640;
  options.height = 360;
  options.frames_dir = out / "frames";
  std::string error;
  auto sink = load_render_sink(options, error);
  INFO(error);
  REQUIRE(sink);
  CHECK(render_modules_loaded() == 1);
  CHECK(render_sinks_created() == 1);
  SyntheticRun synthetic(343, 9.0, 2.0);
  sink->begin(synthetic.run);
  for (long i = 0; i < 4; ++i) sink->write(synthetic.frame(i, i * 0.25));
  sink->end();
  sink.reset();
  CHECK(png_size(out / "frames" / "frame_00003.png") == std::pair{640, 360});
  CHECK(mapped("libvtkRenderingOpenGL2"));

  // A second sink reuses the loaded module.
  auto again = load_render_sink(options, error);
  CHECK(again);
  CHECK(render_modules_loaded() == 1);
  CHECK(render_sinks_created() == 2);
}

TEST_CASE("the loader draws charts through the module", "[loader]") {
  use_built_module();
  const auto out = output_dir("loader_chart");
  ChartSpec spec;
  spec.title = "E* against time";
  spec.x_title = "time (cycles)";
  spec.y_title = "E*";
  spec.series = {Series{"E*", {0, 1, 2, 3}, {1, 2, 2.5, 2.7}, {}, true}};
  std::string error;
  INFO(error);
  REQUIRE(render_chart(spec, out / "chart.png", "egl", error));
  CHECK(std::filesystem::exists(out / "chart.png"));
  CHECK(render_charts_drawn() == 1);

  // Two panels side by side, as figure 11 wants.
  const ChartSpec panels[2] = {spec, spec};
  REQUIRE(render_chart_grid(panels, 2, out / "grid.png", "egl", error));
  CHECK(png_size(out / "grid.png") == std::pair{2 * spec.width, spec.height});
  CHECK(render_charts_drawn() == 2);

  CHECK_FALSE(render_chart(spec, out / "chart_x.png", "x", error));
  CHECK(error.find("DISPLAY") != std::string::npos);
}
