#pragma once
// The engine's only door to pictures: finds libshaker_render.so at run time and calls into it.
// Linking this (shaker_render_loader) pulls in no VTK and no OpenGL; the module, and with it
// VTK and a GL context, is loaded only when a sink or a chart is actually asked for.
#include <filesystem>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "shaker/frame.hpp"
#include "shaker/live_view.hpp"
#include "shaker/render_plugin.hpp"

namespace shaker {

// A new render sink, or nullptr with `error` saying why (module not found, or which GL
// backends were tried and why each failed). The sink's write()/end() throw
// std::runtime_error when a frame or the movie cannot be written.
std::unique_ptr<FrameSink> load_render_sink(const RenderOptions& options, std::string& error);

// Draws a chart into a PNG; false with `error` on failure. `gl` as in RenderOptions::gl.
bool render_chart(const ChartSpec& spec, const std::filesystem::path& png, const std::string& gl,
                  std::string& error);

// Several charts in one PNG, `columns` to a row (figures with panels, e.g. figure 11).
bool render_chart_grid(std::span<const ChartSpec> panels, int columns, const std::filesystem::path& png,
                       const std::string& gl, std::string& error);

// A live window on $DISPLAY driven by `source` (shaker view); returns when the window closes.
// False with `error` when the module or a display is missing.
bool run_live_view(LiveSource& source, const LiveViewOptions& options, std::string& error);

// Where the module is looked for, in order: $SHAKER_RENDER_MODULE, then libshaker_render.so
// beside the running executable, then ../lib/shaker/ from it.
std::vector<std::filesystem::path> render_module_candidates();

// Process-wide counts, so that a test can assert that a numeric run loaded nothing.
long render_modules_loaded();   // 0 or 1: the module is loaded once and kept
long render_sinks_created();    // render windows made through load_render_sink
long render_charts_drawn();     // charts made through render_chart

}  // namespace shaker
