#pragma once
// The contract between the engine binary and the VTK render plugin (render/, built as the
// module libshaker_render.so). The engine dlopen()s the module only when a scene asks for
// pictures, so a numeric run never loads VTK or OpenGL.
#include <filesystem>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "shaker/frame.hpp"

namespace shaker {

struct RenderOptions {
  int width = 1280;
  int height = 720;
  std::string gl = "egl";              // egl | x | osmesa
  std::string colormap = "viridis";
  std::string energy_frame = "lab";    // lab | box: kinetic energy used for the colour
  double energy_min = std::numeric_limits<double>::quiet_NaN();  // NaN: automatic range
  double energy_max = std::numeric_limits<double>::quiet_NaN();
  bool chart = true;                   // energy-fraction chart beside the box
  bool png = true;                     // frames/frame_NNNNN.png
  bool vtp = false;                    // frames/frame_NNNNN.vtp + frames.pvd
  bool movie = false;                  // movie.mp4 from the PNG frames at the end
  double fps = 25;
  std::filesystem::path frames_dir;    // where frames go (out_dir/frames by default)
};

// Plot data for figures: theory as lines, simulation as markers with optional error bars.
struct Series {
  std::string label;
  std::vector<double> x, y, yerr;      // yerr empty: no error bars
  bool line = true;                    // false: markers
};
struct ChartSpec {
  std::string title, x_title, y_title;
  std::vector<Series> series;
  bool log_x = false, log_y = false;
  int width = 1000, height = 700;
};

}  // namespace shaker

// Symbols the module exports (C linkage so that dlsym finds them by name).
extern "C" {
// Returns a new sink, or nullptr with a message in *error naming each backend tried and why it
// failed. The caller owns the sink.
shaker::FrameSink* shaker_render_create_sink(const shaker::RenderOptions* options, std::string* error);
// Writes a chart PNG; returns false with a message in *error.
bool shaker_render_chart(const shaker::ChartSpec* spec, const char* png_path, const char* gl,
                         std::string* error);
}
