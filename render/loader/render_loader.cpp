#include "render_loader.hpp"

#include <dlfcn.h>

#include <atomic>
#include <cstdlib>
#include <mutex>
#include <vector>

namespace shaker {
namespace {

using CreateSink = FrameSink* (*)(const RenderOptions*, std::string*);
using DrawChart = bool (*)(const ChartSpec*, const char*, const char*, std::string*);
using DrawChartGrid = bool (*)(const ChartSpec*, int, int, const char*, const char*, std::string*);
using LiveView = bool (*)(LiveSource*, const LiveViewOptions*, std::string*);

struct RenderModule {
  CreateSink create_sink = nullptr;
  DrawChart draw_chart = nullptr;
  DrawChartGrid draw_chart_grid = nullptr;  // not in render_plugin.hpp: may be missing
  LiveView live_view = nullptr;             // live_view.hpp: may be missing in older modules
};

std::atomic<long> modules_loaded{0}, sinks_created{0}, charts_drawn{0};

// Loads the module once per process and keeps it: sinks it made have their code in it, and
// VTK does not survive being unloaded.
const RenderModule* render_module(std::string& error) {
  static std::mutex guard;
  static RenderModule module;
  static bool loaded = false;
  std::lock_guard lock(guard);
  if (loaded) return &module;
  std::string tried;
  for (const auto& candidate : render_module_candidates()) {
    std::error_code missing;
    if (!std::filesystem::exists(candidate, missing)) {
      tried += "\n  " + candidate.string() + ": not there";
      continue;
    }
    // RTLD_LOCAL: VTK's symbols stay out of the engine's namespace, and the module's own
    // glewInit is found before libGLEW's by the VTK libraries it brings in.
    void* handle = dlopen(candidate.c_str(), RTLD_NOW | RTLD_LOCAL);
    if (!handle) {
      tried += "\n  " + candidate.string() + ": " + dlerror();
      continue;
    }
    module.create_sink = reinterpret_cast<CreateSink>(dlsym(handle, "shaker_render_create_sink"));
    module.draw_chart = reinterpret_cast<DrawChart>(dlsym(handle, "shaker_render_chart"));
    module.draw_chart_grid = reinterpret_cast<DrawChartGrid>(dlsym(handle, "shaker_render_chart_grid"));
    module.live_view = reinterpret_cast<LiveView>(dlsym(handle, "shaker_render_live_view"));
    if (!module.create_sink || !module.draw_chart) {
      tried += "\n  " + candidate.string() + ": not a shaker render module (entry points missing)";
      dlclose(handle);
      continue;
    }
    loaded = true;
    ++modules_loaded;
    return &module;
  }
  error = "cannot load the render module libshaker_render.so; tried:" + tried;
  return nullptr;
}

}  // namespace

std::vector<std::filesystem::path> render_module_candidates() {
  std::vector<std::filesystem::path> candidates;
  if (const char* chosen = std::getenv("SHAKER_RENDER_MODULE"); chosen && *chosen) candidates.emplace_back(chosen);
  std::error_code failure;
  const auto executable = std::filesystem::read_symlink("/proc/self/exe", failure);
  if (!failure) {
    candidates.push_back(executable.parent_path() / "libshaker_render.so");
    candidates.push_back(executable.parent_path().parent_path() / "lib" / "shaker" / "libshaker_render.so");
  }
  return candidates;
}

std::unique_ptr<FrameSink> load_render_sink(const RenderOptions& options, std::string& error) {
  const RenderModule* module = render_module(error);
  if (!module) return nullptr;
  std::unique_ptr<FrameSink> sink(module->create_sink(&options, &error));
  if (sink) ++sinks_created;
  return sink;
}

bool render_chart(const ChartSpec& spec, const std::filesystem::path& png, const std::string& gl,
                  std::string& error) {
  const RenderModule* module = render_module(error);
  if (!module) return false;
  const bool drawn = module->draw_chart(&spec, png.c_str(), gl.c_str(), &error);
  if (drawn) ++charts_drawn;
  return drawn;
}

bool render_chart_grid(std::span<const ChartSpec> panels, int columns, const std::filesystem::path& png,
                       const std::string& gl, std::string& error) {
  const RenderModule* module = render_module(error);
  if (!module) return false;
  if (!module->draw_chart_grid) {
    error = "the render module has no shaker_render_chart_grid (rebuild libshaker_render.so)";
    return false;
  }
  const bool drawn = module->draw_chart_grid(panels.data(), static_cast<int>(panels.size()), columns,
                                             png.c_str(), gl.c_str(), &error);
  if (drawn) ++charts_drawn;
  return drawn;
}

bool run_live_view(LiveSource& source, const LiveViewOptions& options, std::string& error) {
  const RenderModule* module = render_module(error);
  if (!module) return false;
  if (!module->live_view) {
    error = "the render module has no shaker_render_live_view (rebuild libshaker_render.so)";
    return false;
  }
  return module->live_view(&source, &options, &error);
}

long render_modules_loaded() { return modules_loaded.load(); }
long render_sinks_created() { return sinks_created.load(); }
long render_charts_drawn() { return charts_drawn.load(); }

}  // namespace shaker
