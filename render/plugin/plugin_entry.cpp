// The module's two C entry points (render_plugin.hpp). Nothing may escape them: every failure
// becomes a message for the engine.
#include <exception>

#include "figure_chart.hpp"
#include "render_sink.hpp"
#include "shaker/render_plugin.hpp"

#define SHAKER_RENDER_EXPORT extern "C" __attribute__((visibility("default")))

SHAKER_RENDER_EXPORT shaker::FrameSink* shaker_render_create_sink(const shaker::RenderOptions* options,
                                                                  std::string* error) {
  std::string message;
  try {
    if (!options) {
      message = "no render options";
    } else if (auto sink = shaker::render::RenderSink::create(*options, message)) {
      return sink.release();
    }
  } catch (const std::exception& failure) {
    message = failure.what();
  } catch (...) {
    message = "unknown failure while making the render sink";
  }
  if (error) *error = message;
  return nullptr;
}

SHAKER_RENDER_EXPORT bool shaker_render_chart(const shaker::ChartSpec* spec, const char* png_path,
                                              const char* gl, std::string* error) {
  std::string message;
  try {
    if (!spec || !png_path) {
      message = "no chart or no file name";
    } else if (shaker::render::render_figure(*spec, png_path, gl ? gl : "egl", message)) {
      return true;
    }
  } catch (const std::exception& failure) {
    message = failure.what();
  } catch (...) {
    message = "unknown failure while drawing the chart";
  }
  if (error) *error = message;
  return false;
}

// Beyond render_plugin.hpp (an addition, not a change of it): several charts in one PNG, for
// figures with panels. The loader looks it up by this name; see render_loader.hpp.
SHAKER_RENDER_EXPORT bool shaker_render_chart_grid(const shaker::ChartSpec* panels, int count, int columns,
                                                   const char* png_path, const char* gl, std::string* error) {
  std::string message;
  try {
    if (!panels || count < 1 || !png_path) {
      message = "no charts or no file name";
    } else if (shaker::render::render_figure_grid({panels, static_cast<std::size_t>(count)}, columns, png_path,
                                                  gl ? gl : "egl", message)) {
      return true;
    }
  } catch (const std::exception& failure) {
    message = failure.what();
  } catch (...) {
    message = "unknown failure while drawing the charts";
  }
  if (error) *error = message;
  return false;
}
